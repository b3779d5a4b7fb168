# Broken-config tests: pstac must reject each tests/bad_config/NAME.ini (2 ranks, no hang)
# with output matching NAME.expect. NAME.ini may be absent on purpose (missing_file).
if(TARGET pstac)
  set(bad_config_dir ${PROJECT_SOURCE_DIR}/tests/bad_config)
  file(GLOB bad_config_expects CONFIGURE_DEPENDS ${bad_config_dir}/*.expect)
  foreach(expect ${bad_config_expects})
    get_filename_component(name ${expect} NAME_WE)
    set(test_name "cli/bad_config: ${name}")
    add_test(NAME "${test_name}"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_config.sh $<TARGET_FILE:pstac>
                     ${bad_config_dir}/${name}.ini ${expect})
    set_tests_properties("${test_name}" PROPERTIES LABELS unit TIMEOUT 90
                         ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()

# A short real run: results, snapshots that read back as XDMF + HDF5, a reloadable config.
if(TARGET pstac)
  add_test(NAME "cli/pile_run_directory"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_pile_run.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pile_run)
  set_tests_properties("cli/pile_run_directory" PROPERTIES LABELS unit TIMEOUT 400
                       SKIP_RETURN_CODE 77
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # Moving meshes on 1, 2 and 4 ranks: the same particles and mesh force history.
  add_test(NAME "cli/mesh_rank_independence"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mesh_rank_independence.sh
                   $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mesh_ranks)
  set_tests_properties("cli/mesh_rank_independence" PROPERTIES LABELS mpi TIMEOUT 600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # A force-controlled piston on 1 and 2 ranks: statistics agree (trajectories need not).
  add_test(NAME "cli/piston_statistics"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_piston_statistics.sh
                   $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/piston)
  set_tests_properties("cli/piston_statistics" PROPERTIES LABELS mpi TIMEOUT 600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # A pile on one side of the domain: re-partitioning brings the work imbalance down.
  add_test(NAME "cli/load_balance"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_load_balance.sh
                   $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/load_balance)
  set_tests_properties("cli/load_balance" PROPERTIES LABELS mpi TIMEOUT 800
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # [simulation] backend: cuda on a GPU agrees with cpu; without one, a clear error.
  add_test(NAME "cli/backend_choice"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_backend.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/backend_choice)
  set_tests_properties("cli/backend_choice" PROPERTIES LABELS "unit;gpu" TIMEOUT 300
                       ENVIRONMENT "${PSTAC_TEST_ENV}")
  # The rheometer's F and T history on 1 and 2 ranks, eq. 6.5 and the energy integral.
  add_test(NAME "cli/rheometer_rank_independence"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_rheometer_ranks.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rheometer_ranks)
  set_tests_properties("cli/rheometer_rank_independence" PROPERTIES LABELS mpi TIMEOUT 900
                       FAIL_REGULAR_EXPRESSION "FAIL "
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # The fill-height study end to end with two tiny fills.
  add_test(NAME "cli/fill_height_study"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_fill_height.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fill_height)
  set_tests_properties("cli/fill_height_study" PROPERTIES LABELS mpi TIMEOUT 900
                       FAIL_REGULAR_EXPRESSION "FAIL "
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # Full-size case 1 and its fill-height study (not run by CI; wall times in docs/calibration.md).
  add_test(NAME "long/rheometer_glass_beads"
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -n 2 $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR}/config/rheometer-glass-beads.ini --quiet
                   --set output.dir=${CMAKE_CURRENT_BINARY_DIR}/long_rheometer_glass)
  set_tests_properties("long/rheometer_glass_beads" PROPERTIES LABELS long TIMEOUT 14400
                       ENVIRONMENT "${PSTAC_TEST_ENV}")
  add_test(NAME "long/fill_height_glass_beads"
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -n 2 $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR}/config/fill-height-glass-beads.ini --quiet
                   --set output.dir=${CMAKE_CURRENT_BINARY_DIR}/long_fill_height_glass)
  set_tests_properties("long/fill_height_glass_beads" PROPERTIES LABELS long TIMEOUT 28800
                       ENVIRONMENT "${PSTAC_TEST_ENV}")
  # docs/config-reference.md is generated from the schemas and must be kept current.
  add_test(NAME "cli/config_reference_current"
           COMMAND bash -c "$<TARGET_FILE:pstac> --write-config-reference ref.md && diff -u ${PROJECT_SOURCE_DIR}/docs/config-reference.md ref.md"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("cli/config_reference_current" PROPERTIES LABELS unit
                       ENVIRONMENT "${PSTAC_TEST_ENV}")
  # The impact diagnosis example (config/diagnose/impacts) runs as the README says.
  add_test(NAME "cli/diagnose_example"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_diagnose_example.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/diagnose_example)
  set_tests_properties("cli/diagnose_example" PROPERTIES LABELS mpi TIMEOUT 300
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # The repose example's JKR case (piles: 8-20 minutes): ctest --preset long -R diagnose_repose.
  add_test(NAME "long/diagnose_repose"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_diagnose_repose.sh
                   $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/diagnose_repose)
  set_tests_properties("long/diagnose_repose" PROPERTIES LABELS long TIMEOUT 3600
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # A restart with another time step ends at the requested time, not step count.
  add_test(NAME "cli/restart_end_time"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_restart_time.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/restart_end_time)
  set_tests_properties("cli/restart_end_time" PROPERTIES LABELS unit TIMEOUT 300)
  # A run that fails at start-up keeps the earlier results; a restart never reads from the
  # folder it would overwrite.
  add_test(NAME "cli/results_kept_on_failed_start"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_results_kept.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/results_kept)
  set_tests_properties("cli/results_kept_on_failed_start" PROPERTIES LABELS unit TIMEOUT 300)
  # --check builds the set-up (pairs, regions, STL, restart file) and writes nothing.
  add_test(NAME "cli/check_builds_setup"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_check_builds.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/check_builds)
  set_tests_properties("cli/check_builds_setup" PROPERTIES LABELS unit TIMEOUT 120)
  # SIGKILL of one rank: no hang, a whole checkpoint, and a restart equal bit for bit.
  add_test(NAME "cli/kill_and_resume"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_kill_resume.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)
  set_tests_properties("cli/kill_and_resume" PROPERTIES LABELS mpi TIMEOUT 300
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  # A damaged checkpoint, or one from another set-up, is refused with its file named.
  add_test(NAME "cli/checkpoint_damage"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint_damage.sh $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_damage)
  set_tests_properties("cli/checkpoint_damage" PROPERTIES LABELS unit TIMEOUT 300)
  # With nothing held out the diagnosis lists what meets the data and names no cause.
  add_test(NAME "cli/diagnose_no_holdout"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_diagnose_no_holdout.sh
                   $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/diagnose_no_holdout)
  set_tests_properties("cli/diagnose_no_holdout" PROPERTIES LABELS mpi TIMEOUT 300
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endif()
