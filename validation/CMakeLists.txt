# Validation cases: each prints one PASS/FAIL line per quantity; label validation, 2 ranks.
# Defaults for the cases when tests/ (which sets them) is not part of the build.
if(NOT DEFINED PSTAC_MPIEXEC)
  set(PSTAC_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
endif()
if(NOT DEFINED PSTAC_TEST_ENV)
  set(PSTAC_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     OMPI_MCA_rmaps_base_oversubscribe=1 PSTAC_PYTHON=/usr/bin/python3)
endif()
# A case run by a script: `bash SCRIPT PSTAC_EXE SOURCE_DIR BUILD_DIR/WORK [ARGS...]`, failing
# on any "FAIL " line, alone on the machine (two 2-rank cases side by side each run slower).
# LABEL (default validation) and ARGS (passed after WORK) are optional.
function(pstac_validation_script name script work timeout)
  cmake_parse_arguments(PARSE_ARGV 4 opt "" "LABEL" "ARGS")
  if(NOT opt_LABEL)
    set(opt_LABEL validation)
  endif()
  add_test(NAME validation/${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${work} ${opt_ARGS})
  set_tests_properties(validation/${name} PROPERTIES LABELS ${opt_LABEL} TIMEOUT ${timeout}
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
endfunction()
file(GLOB case_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${case_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
