# Lid-driven cavity against Ghia, Ghia & Shin (1982), 2 ranks (see README.md). Default test run:
# Re 100 and 400 on the configs' 64 x 64 graded grids (about 30 and 20 s on 2 idle cores);
# label long: 128 x 128.
# Alone (RUN_SERIAL), as the other 2-rank validations: two side by side on 2 cores run each
# about 2.5 times slower.
if(TARGET pstac AND TARGET pstac_cfd)
  # name, Re, cells, label, timeout (s)
  foreach(spec "cfd_cavity_re100;100;64;validation;600" "cfd_cavity_re400;400;64;validation;600"
          "cfd_cavity_re100_fine;100;128;long;3600" "cfd_cavity_re400_fine;400;128;long;3600")
    list(GET spec 0 name)
    list(GET spec 1 re)
    list(GET spec 2 cells)
    list(GET spec 3 label)
    list(GET spec 4 timeout)
    # Tolerance: 2 % of the lid speed on Ghia's points, about the spread between independent
    # second-order solutions at these resolutions and Ghia's 129 x 129 multigrid tables.
    add_test(NAME validation/${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cavity.sh $<TARGET_FILE:pstac>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${re} ${cells} 0.02)
    set_tests_properties(validation/${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                         ENVIRONMENT "${PSTAC_TEST_ENV};PSTAC_MPIEXEC=${MPIEXEC_EXECUTABLE}"
                         FAIL_REGULAR_EXPRESSION "FAIL " RUN_SERIAL TRUE)
  endforeach()
endif()
