# V_max stage against synthetic twin data (see README.md); long: about 5 rheometer runs.
if(TARGET pstac)
  add_test(NAME validation/vmax_twin
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_vmax_twin.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(validation/vmax_twin PROPERTIES LABELS long TIMEOUT 7200
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL ")
endif()
