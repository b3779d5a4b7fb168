# Validation cases: each prints one PASS/FAIL line per quantity; label validation, 2 ranks.
# Defaults for the cases when tests/ (which sets them) is not part of the build.
if(NOT DEFINED PSTAC_MPIEXEC)
  set(PSTAC_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
endif()
if(NOT DEFINED PSTAC_TEST_ENV)
  set(PSTAC_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     OMPI_MCA_rmaps_base_oversubscribe=1 PSTAC_PYTHON=/usr/bin/python3)
endif()
# A case run by a script: `bash SCRIPT PSTAC_EXE SOURCE_DIR BUILD_DIR/WORK`, failing on any
# "FAIL " line, alone on the machine (two 2-rank cases side by side each run slower).
function(pstac_validation_script name script work timeout)
  add_test(NAME validation/${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${work})
  set_tests_properties(validation/${name} PROPERTIES LABELS validation TIMEOUT ${timeout}
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
endfunction()
file(GLOB case_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${case_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
