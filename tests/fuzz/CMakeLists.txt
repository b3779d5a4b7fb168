# Fuzz targets (fuzz_NAME.cpp, each a LLVMFuzzerTestOneInput over one reader). In every build
# they link the built-in mutation driver and a short run of each is a unit test; with
# PSTAC_FUZZ_LIBFUZZER (clang; scripts/fuzz) they link libFuzzer instead, for long runs.
option(PSTAC_FUZZ_LIBFUZZER "Link the fuzz targets with libFuzzer (needs clang)" OFF)
set(PSTAC_FUZZ_RUNS 50000 CACHE STRING "Executions of each fuzz target in the default tests")

function(pstac_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(PSTAC_FUZZ_LIBFUZZER)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE fuzz_driver.cpp)
    file(GLOB seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
    add_test(NAME "fuzz/${name}" COMMAND fuzz_${name} --runs ${PSTAC_FUZZ_RUNS} --seed 1 ${seeds})
    set_tests_properties("fuzz/${name}" PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endfunction()

pstac_fuzz_target(ini pstac_core)
pstac_fuzz_target(stl pstac_mesh)
pstac_fuzz_target(csv pstac_io pstac_dem)
pstac_fuzz_target(checkpoint pstac_io pstac_dem)
