# The pressure drop through a fixed bed against Ergun (Gidaspow drag) and the Di Felice bed
# relation, unresolved CFD-DEM on 2 ranks, in the bed's core (3 %). About 20 s.
if(TARGET pstac AND TARGET pstac_coupling)
  add_test(NAME validation/coupled_ergun_bed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_ergun.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ergun)
  set_tests_properties(validation/coupled_ergun_bed PROPERTIES LABELS validation TIMEOUT 600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
endif()
