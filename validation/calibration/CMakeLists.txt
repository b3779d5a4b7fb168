# Calibration of the 2 mm glass-bead avatar (see README.md), on 2 ranks. Default test run
# (label validation): each stage on its own with the reduced VE beds and 8 replicates per trial,
# about 4 and 2 minutes on 2 idle cores. Label long (not run by CI): the two-stage study with its
# coupled step on the reduced beds (5-8 min, 64-72 runs), and the thesis-size beds.

if(TARGET pstac)
  # name, size argument of run_calibration.sh, label, timeout (s)
  foreach(spec "glass_calibration_ve1;ve1;validation;1500" "glass_calibration_ve2;ve2;validation;1500"
          "glass_calibration;reduced;long;3000" "glass_calibration_full;full;long;14400")
    list(GET spec 0 name)
    list(GET spec 1 size)
    list(GET spec 2 label)
    list(GET spec 3 timeout)
    add_test(NAME validation/${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_calibration.sh $<TARGET_FILE:pstac>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${size} ${size})
    # Alone (RUN_SERIAL): two 2-rank studies side by side on 2 cores run 2.4 times slower each
    # (ranks that wait for each other's halo lose their time slices), and on a machine at twice
    # the load a 2-rank run is already 4 times slower (5.8 s -> 24 s for one VE run), which
    # took the ve1 stage past its timeout when it shared the cores with ve2.
    set_tests_properties(validation/${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                         ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                         FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
  endforeach()
endif()
