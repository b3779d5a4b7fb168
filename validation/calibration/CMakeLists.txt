# Calibration of the 2 mm glass-bead avatar (see README.md): the whole study on 2 ranks with
# the reduced VE beds (label validation), and at full size (label long, not run by CI).

if(TARGET pstac)
  add_test(NAME validation/glass_calibration
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reduced reduced)
  # 3 replicates per trial and the study's coupled step make it converge in every realization
  # tried (round-off changed by the time-step fraction; docs/calibration.md, "Results"); about
  # 33 VE runs: 2.5 min on idle cores, longer when the cores are shared.
  set_tests_properties(validation/glass_calibration PROPERTIES LABELS validation TIMEOUT 900
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
  add_test(NAME validation/glass_calibration_full
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/full full)
  set_tests_properties(validation/glass_calibration_full PROPERTIES LABELS long TIMEOUT 14400
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
endif()
