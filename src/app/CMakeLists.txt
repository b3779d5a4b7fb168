# The pstac executable.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pstac ${app_srcs})
target_link_libraries(pstac PRIVATE pstac_studies pstac_scenarios pstac_options)
set_target_properties(pstac PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET pstac_cfd)
  target_link_libraries(pstac PRIVATE pstac_cfd pstac_coupling)
  target_compile_definitions(pstac PRIVATE PSTAC_WITH_CFD=1)
endif()
