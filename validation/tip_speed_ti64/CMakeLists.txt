# Tip-speed trend of the reduced Ti-6Al-4V rheometer (thesis cases 2B-2D: 100, 70, 40 mm/s) with
# the thesis-value material (not a pstac-calibrated avatar); see README.md.
if(TARGET pstac)
  add_test(NAME validation/tip_speed_ti64
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tip_speed.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(validation/tip_speed_ti64 PROPERTIES LABELS long TIMEOUT 3600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
endif()
