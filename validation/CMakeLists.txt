# Validation cases: each prints one PASS/FAIL line per quantity; label validation, 2 ranks.
# Defaults for the cases when tests/ (which sets them) is not part of the build.
if(NOT DEFINED PSTAC_MPIEXEC)
  set(PSTAC_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
endif()
if(NOT DEFINED PSTAC_TEST_ENV)
  set(PSTAC_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     OMPI_MCA_rmaps_base_oversubscribe=1 PSTAC_PYTHON=/usr/bin/python3)
endif()
file(GLOB case_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${case_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
