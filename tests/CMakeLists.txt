# Unit tests (label unit), MPI tests (label mpi, at 1, 2 and 4 ranks) and CLI tests.
include(Catch)

# Open MPI refuses root without these; CI runs as root on 2 cores. PMIx's munge security
# plugin retries a munge socket for 2.3 s on every MPI start where munge is installed but
# not running (this machine, CI): the tests start MPI hundreds of times, so it is left out.
set(PSTAC_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=1 PMIX_MCA_psec=^munge PSTAC_PYTHON=/usr/bin/python3)
set(PSTAC_TEST_ENV ${PSTAC_TEST_ENV} PARENT_SCOPE)
set(PSTAC_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
set(PSTAC_MPIEXEC ${PSTAC_MPIEXEC} PARENT_SCOPE)

function(pstac_catch_target name)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PSTAC_CATCH2_MAJOR=${PSTAC_CATCH2_MAJOR}
                                             PSTAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             PSTAC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(PSTAC_CATCH2_MAJOR GREATER_EQUAL 3)
    target_link_libraries(${name} PRIVATE Catch2::Catch2)
  else()
    target_link_libraries(${name} PRIVATE Catch2::Catch2)
  endif()
endfunction()

# pstac_unit_tests(NAME DIR LIBS...): every tests/unit/DIR/*.cpp into one Catch2 binary,
# each TEST_CASE registered with ctest under label unit.
function(pstac_unit_tests name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  if(PSTAC_CATCH2_MAJOR GREATER_EQUAL 3)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain)
  else()
    add_executable(${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/catch_main.cpp)
  endif()
  pstac_catch_target(${name} ${ARGN})
  catch_discover_tests(${name} TEST_PREFIX "${dir}: " PROPERTIES LABELS unit
                       ENVIRONMENT "${PSTAC_TEST_ENV}")
endfunction()

# pstac_mpi_tests(NAME DIR LIBS...): tests/mpi/DIR/*.cpp run under mpirun at 1, 2 and 4 ranks.
function(pstac_mpi_tests name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_catch_main.cpp)
  pstac_catch_target(${name} ${ARGN})
  foreach(n 1 2 4)
    add_test(NAME "mpi/${dir} np=${n}"
             COMMAND ${PSTAC_MPIEXEC} -n ${n} $<TARGET_FILE:${name}>)
    set_tests_properties("mpi/${dir} np=${n}" PROPERTIES LABELS mpi
                         ENVIRONMENT "${PSTAC_TEST_ENV}" TIMEOUT 300)
  endforeach()
endfunction()

pstac_unit_tests(test_core core pstac_core)
pstac_unit_tests(test_dem dem pstac_dem)
pstac_unit_tests(test_parallel parallel pstac_parallel)
pstac_unit_tests(test_io io pstac_io)
pstac_unit_tests(test_scenarios scenarios pstac_scenarios)
pstac_unit_tests(test_mesh mesh pstac_mesh)
pstac_unit_tests(test_studies studies pstac_studies)
pstac_mpi_tests(test_mpi_core core pstac_core)
pstac_mpi_tests(test_mpi_io io pstac_io)
pstac_mpi_tests(test_mpi_dem dem pstac_scenarios)
pstac_mpi_tests(test_mpi_studies studies pstac_studies)
if(TARGET pstac_cfd)
  pstac_unit_tests(test_cfd cfd pstac_cfd)
  pstac_mpi_tests(test_mpi_cfd cfd pstac_cfd)
  target_compile_definitions(test_mpi_cfd PRIVATE PSTAC_TEST_PETSC=1)
  pstac_unit_tests(test_coupling coupling pstac_coupling)
  pstac_mpi_tests(test_mpi_coupling coupling pstac_coupling)
endif()

# Command-line and broken-config tests run the real executable (see tests/cli/).
add_subdirectory(cli)
add_subdirectory(fuzz)

if(PSTAC_HAVE_CUDA)
  add_subdirectory(gpu)
endif()
