# Calibration of the 2 mm glass-bead avatar (see README.md): the whole study on 2 ranks with
# the reduced VE beds, and at full size; both label long (not run by CI).

if(TARGET pstac)
  add_test(NAME validation/glass_calibration
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reduced reduced)
  # Label long, not validation: with 3 replicates per trial and the coupled step it converged in
  # 3 of 4 realizations (time-step fractions 0.02, 0.0199, 0.0201 passed; 0.0198 failed: VE2
  # ceiling 1.1 deg below VE1), since a 3-replicate mean still scatters by up to 2 deg between
  # realizations (docs/calibration.md, "Known problems"). 2-3 min per run of the test.
  set_tests_properties(validation/glass_calibration PROPERTIES LABELS long TIMEOUT 900
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
  add_test(NAME validation/glass_calibration_full
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/full full)
  set_tests_properties(validation/glass_calibration_full PROPERTIES LABELS long TIMEOUT 14400
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
endif()
