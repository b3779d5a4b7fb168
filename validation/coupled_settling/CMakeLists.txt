# A single sphere settling to its terminal velocity (Schiller-Naumann), unresolved CFD-DEM on
# 2 ranks: one-way and two-way, and the two-way run on 1 rank (rank independence). Seconds.
if(TARGET pstac AND TARGET pstac_coupling)
  add_test(NAME validation/coupled_settling_sphere
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_settling.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/settling)
  set_tests_properties(validation/coupled_settling_sphere PROPERTIES LABELS validation TIMEOUT 600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
endif()
