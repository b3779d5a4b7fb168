# Chung & Ooi (2011) two-body benchmarks: serial, header-only contact laws plus the host-only
# restitution matching and the two-body step of the impact scenario; no solver, MPI or config loader needed.
add_executable(validate_chung_ooi validate_chung_ooi.cpp
               ${PROJECT_SOURCE_DIR}/src/dem/contact/hertz_restitution.cpp
               ${PROJECT_SOURCE_DIR}/src/dem/contact/pair_setup.cpp
               ${PROJECT_SOURCE_DIR}/src/dem/two_body_impact.cpp)
target_include_directories(validate_chung_ooi PRIVATE ${PROJECT_SOURCE_DIR}/src
                                                 ${PROJECT_SOURCE_DIR}/validation)
target_link_libraries(validate_chung_ooi PRIVATE pstac_options)
target_compile_definitions(validate_chung_ooi
                           PRIVATE PSTAC_CHUNG_OOI_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_test(NAME validation/chung_ooi
         COMMAND validate_chung_ooi --out ${CMAKE_CURRENT_BINARY_DIR}/curves)
set_tests_properties(validation/chung_ooi PROPERTIES LABELS validation TIMEOUT 600)
