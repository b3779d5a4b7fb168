# Broken-config tests: pstac must reject each tests/bad_config/NAME.ini (2 ranks, no hang)
# with output matching NAME.expect. NAME.ini may be absent on purpose (missing_file).
if(TARGET pstac)
  set(bad_config_dir ${PROJECT_SOURCE_DIR}/tests/bad_config)
  file(GLOB bad_config_expects CONFIGURE_DEPENDS ${bad_config_dir}/*.expect)
  foreach(expect ${bad_config_expects})
    get_filename_component(name ${expect} NAME_WE)
    # cfd_*: the CFD scenario exists only where PETSc was found.
    if(name MATCHES "^cfd_" AND NOT TARGET pstac_cfd)
      continue()
    endif()
    set(test_name "cli/bad_config: ${name}")
    add_test(NAME "${test_name}"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_config.sh $<TARGET_FILE:pstac>
                     ${bad_config_dir}/${name}.ini ${expect})
    set_tests_properties("${test_name}" PROPERTIES LABELS unit TIMEOUT 90
                         ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()

# pstac_script_test(NAME SCRIPT WORK LABELS TIMEOUT [PROPERTY VALUE]...): runs
# `bash SCRIPT PSTAC_EXE SOURCE_DIR BUILD_DIR/WORK` with the test environment and mpirun known.
function(pstac_script_test name script work labels timeout)
  add_test(NAME "${name}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:pstac>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${work})
  set_tests_properties("${name}" PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
                       ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}" ${ARGN})
endfunction()

# A short real run: results, snapshots that read back as XDMF + HDF5, a reloadable config.
if(TARGET pstac)
  pstac_script_test("cli/pile_run_directory" check_pile_run.sh pile_run unit 400
                    SKIP_RETURN_CODE 77)
  # The farm study: designs, table, resume, retry, kill and restart.
  pstac_script_test("cli/farm" check_farm.sh farm mpi 600)
  # The surrogate studies: train on 1 and 2 ranks, predict, a table with a missing output.
  pstac_script_test("cli/train_predict" check_train.sh train mpi 300)
  # The Gaussian process, the operator query, proposals and a farm of a table of points.
  pstac_script_test("cli/gp_query" check_gp_query.sh gp_query mpi 300)
  # Bonded grains ([bonds]): a bonded block hits a plate on 1 and 2 ranks (about 20 s).
  pstac_script_test("cli/bonded_drop" check_bonded_drop.sh bonded_drop mpi 300)
  # scenario = point_load on a small core: mould run, sample file, 1 and 2 ranks from it (20 s).
  pstac_script_test("cli/point_load" check_point_load.sh point_load mpi 300)
  # Is the point-load example's rate quasi-static? Eight cores at 2 and 0.5 mm/s (long, ~8 min).
  pstac_script_test("long/point_load_rate" check_point_load_rate.sh point_load_rate long 1200)
  # scenario = drilling: a Castlegate-strength core drilled at 60 N, and by an STL bit (~50 s).
  pstac_script_test("cli/drilling" check_drilling.sh drilling mpi 400)
  # The thesis' trends: three cores at 60 and 30 N, and wet at 60 N (long, about 10 minutes).
  pstac_script_test("long/drilling_wob" check_drilling_wob.sh drilling_wob long 1800)
  if(TARGET pstac_coupling)
    # Wet drilling coupled to the fluid: one core with water (~35 s); three cores dry, with
    # water and with a mud, the wet-over-dry time ratios (long, about 4 minutes).
    pstac_script_test("cli/drilling_coupled" check_drilling_coupled.sh drilling_coupled mpi 600)
    pstac_script_test("long/drilling_coupled_trend" check_drilling_coupled.sh
                      drilling_coupled_trend long 1800)
  endif()
  # The rock calibration study on the small soft core, and the calibrated avatar's own test.
  pstac_script_test("cli/calibrate_rock" check_calibrate_rock.sh calibrate_rock mpi 900)
  # The small spreading design, one command to map PNGs with an active-learning round (long).
  pstac_script_test("long/spreading_map" check_spreading_map.sh spreading_map long 1800)
  # The same through a real one-node Slurm (array + dependent gather); needs root to start it.
  pstac_script_test("cli/farm_slurm" check_farm_slurm.sh farm_slurm mpi 600 RUN_SERIAL TRUE)
  # The rest check: a pile with a tangential spring ends at rest, a pure-slider pile creeps.
  pstac_script_test("cli/pile_rest_check" check_pile_rest.sh pile_rest unit 400)
  # The spreading examples (roller and piston), outputs and plots; 1 and 2 ranks agree bit for
  # bit. About 80, 60 and 90 s idle; the work folder's name picks the part.
  foreach(part example piston ranks)
    pstac_script_test("cli/spreading_${part}" check_spreading.sh spreading_${part} mpi 1200)
  endforeach()
  # Moving meshes on 1, 2 and 4 ranks: the same particles and mesh force history.
  pstac_script_test("cli/mesh_rank_independence" check_mesh_rank_independence.sh mesh_ranks mpi 600)
  # A force-controlled piston on 1 and 2 ranks: statistics agree (trajectories need not).
  pstac_script_test("cli/piston_statistics" check_piston_statistics.sh piston mpi 600)
  # A pile on one side of the domain: re-partitioning brings the work imbalance down.
  pstac_script_test("cli/load_balance" check_load_balance.sh load_balance mpi 800)
  # [simulation] backend: cuda on a GPU agrees with cpu; without one, a clear error.
  pstac_script_test("cli/backend_choice" check_backend.sh backend_choice "unit;gpu" 300)
  # The rheometer's F and T history on 1 and 2 ranks, eq. 6.5 and the energy integral.
  pstac_script_test("cli/rheometer_rank_independence" check_rheometer_ranks.sh rheometer_ranks mpi
                    900 FAIL_REGULAR_EXPRESSION "FAIL ")
  # The fill-height study end to end with two tiny fills.
  pstac_script_test("cli/fill_height_study" check_fill_height.sh fill_height mpi 900
                    FAIL_REGULAR_EXPRESSION "FAIL ")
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
  if(TARGET pstac_cfd)
    # A fluid body moved by a mesh motion: the spinning cylinder's Magnus lift.
    pstac_script_test("cli/cfd_rotating_cylinder_lift" check_rotating_cylinder.sh
                      rotating_cylinder mpi 300)
    # A force-controlled immersed body held by the fluid's load (long, about 3.5 minutes).
    pstac_script_test("long/cfd_held_cylinder" check_held_cylinder.sh held_cylinder long 1200)
  endif()
  # The impact diagnosis example (config/diagnose/impacts) runs as the README says.
  pstac_script_test("cli/diagnose_example" check_diagnose_example.sh diagnose_example mpi 300)
  # The repose example's JKR case (piles: 8-20 minutes): ctest --preset long -R diagnose_repose.
  pstac_script_test("long/diagnose_repose" check_diagnose_repose.sh diagnose_repose long 3600)
  # A restart with another time step ends at the requested time, not step count.
  pstac_script_test("cli/restart_end_time" check_restart_time.sh restart_end_time unit 300)
  # A run that fails at start-up keeps the earlier results; a restart never reads from the
  # folder it would overwrite.
  pstac_script_test("cli/results_kept_on_failed_start" check_results_kept.sh results_kept unit 300)
  # --check builds the set-up (pairs, regions, STL, restart file) and writes nothing.
  pstac_script_test("cli/check_builds_setup" check_check_builds.sh check_builds unit 120)
  # SIGKILL of one rank: no hang, a whole checkpoint, and a restart equal bit for bit.
  pstac_script_test("cli/kill_and_resume" check_kill_resume.sh kill_resume mpi 300)
  # A damaged checkpoint, or one from another set-up, is refused with its file named.
  pstac_script_test("cli/checkpoint_damage" check_checkpoint_damage.sh checkpoint_damage unit 300)
  # With nothing held out the diagnosis lists what meets the data and names no cause.
  pstac_script_test("cli/diagnose_no_holdout" check_diagnose_no_holdout.sh diagnose_no_holdout mpi 300)
endif()
