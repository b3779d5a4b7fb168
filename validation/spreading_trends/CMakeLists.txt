# Spreading trends of the thesis against pstac's scatter (label long: 15 farms' worth of runs).
# heap + roughness: 15 runs of the 3 mm strip, about 15 min on 2 cores; psd: 12 runs, 6 of
# them polydisperse (about 50 min each on one core: run it on a GPU, --backend cuda).
if(TARGET pstac)
  foreach(spec "spreading_trends;heap,roughness;cpu;3600" "spreading_trends_psd;psd;cuda;7200")
    list(GET spec 0 name)
    list(GET spec 1 checks)
    list(GET spec 2 backend)
    list(GET spec 3 timeout)
    add_test(NAME long/${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_trends.py
                     $<TARGET_FILE:pstac> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name}
                     --checks ${checks} --backend ${backend} ${PSTAC_MPIEXEC})
    set_tests_properties(long/${name} PROPERTIES LABELS long TIMEOUT ${timeout}
                         ENVIRONMENT "${PSTAC_TEST_ENV}" RUN_SERIAL TRUE)
  endforeach()
endif()
