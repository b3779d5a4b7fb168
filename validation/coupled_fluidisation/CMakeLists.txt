# The onset of fluidisation of a small bed (1000 beads) against Ergun, unresolved CFD-DEM on 2
# ranks: two packed and two fluidised runs, each settling the same bed dry first. About 3 min.
if(TARGET pstac AND TARGET pstac_coupling)
  add_test(NAME validation/coupled_fluidisation
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fluidisation.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fluidisation)
  set_tests_properties(validation/coupled_fluidisation PROPERTIES LABELS validation TIMEOUT 1200
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                       FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
endif()
