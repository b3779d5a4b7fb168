# Hidden-effect tests of the diagnosis on oblique impacts (2 ranks, label validation).
add_test(NAME validation/diagnosis_hidden
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_hidden_effects.py
                 $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cases ${PSTAC_MPIEXEC})
# Alone, like the calibration tests (see validation/calibration/CMakeLists.txt).
set_tests_properties(validation/diagnosis_hidden PROPERTIES LABELS validation
                     ENVIRONMENT "${PSTAC_TEST_ENV}" TIMEOUT 1200 RUN_SERIAL TRUE)
