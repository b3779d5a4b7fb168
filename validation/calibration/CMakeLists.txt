# Calibration of the 2 mm glass-bead avatar (see README.md): the whole study on 2 ranks with
# the reduced VE beds (label validation), and at full size (label long, not run by CI).

if(TARGET pstac)
  add_test(NAME validation/glass_calibration
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reduced reduced)
  # Label long, not validation: on the reduced 2000-bead VEs with one replicate the VE2 angle
  # at mu_pv = 1.5 scatters by about 1 deg between realizations (a change of round-off is
  # enough), and its ceiling lies within that of the 21.5 deg target, so the study converges
  # in some realizations and not in others (docs/calibration.md, "Known problems").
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
