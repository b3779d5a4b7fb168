# Energy conservation of an elastic, frictionless box of 1000 particles (see README.md):
# the full Solver under MPI on 2 ranks.
add_executable(validate_energy_box validate_energy_box.cpp)
target_link_libraries(validate_energy_box PRIVATE pstac_dem)

# PSTAC_MPIEXEC and PSTAC_TEST_ENV: tests/CMakeLists.txt, else validation/CMakeLists.txt.

add_test(NAME validation/energy_box
         COMMAND ${PSTAC_MPIEXEC} -n 2 $<TARGET_FILE:validate_energy_box>)
set_tests_properties(validation/energy_box PROPERTIES LABELS validation TIMEOUT 600
                     ENVIRONMENT "${PSTAC_TEST_ENV}" FAIL_REGULAR_EXPRESSION "FAIL ")
