# Calibration of the 2 mm glass-bead avatar (see README.md): the whole study on 2 ranks with
# the reduced VE beds (label validation), and at full size (label long, not run by CI).

if(TARGET pstac)
  add_test(NAME validation/glass_calibration
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reduced reduced)
  # 8 replicates per trial (run_calibration.sh): converged in every round-off realization tried
  # (time-step fractions 0.0198, 0.02, 0.0199, 0.0201, 0.0197, 0.0202; with 3 replicates 0.0198
  # failed), though in 5 of the 6 a VE1 or VE2 mean is only 0.05-0.3 deg inside the tolerance
  # (docs/calibration.md, "Known problems"). 4 min 46 s - 7 min 37 s per run on 2 shared
  # cores; the timeout leaves room for a loaded machine.
  set_tests_properties(validation/glass_calibration PROPERTIES LABELS validation TIMEOUT 1500
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
  add_test(NAME validation/glass_calibration_full
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/full full)
  set_tests_properties(validation/glass_calibration_full PROPERTIES LABELS long TIMEOUT 14400
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
endif()
