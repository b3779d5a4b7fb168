# CUDA backend: kernels and launchers. Physics comes from the same PSTAC_HD headers as the CPU
# path (src/dem/contact/*.hpp); nothing here writes a contact formula again.
file(GLOB cuda_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cu
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pstac_cuda STATIC ${cuda_srcs})
target_include_directories(pstac_cuda PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pstac_cuda PUBLIC CUDA::cudart pstac_dem)
target_compile_options(pstac_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
set_target_properties(pstac_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF
                                            POSITION_INDEPENDENT_CODE ON)

# GPU benchmark (bench/gpu_bench.cpp): dense beds of N particles, particle-steps/s, bytes
# per particle-step and the fraction of the measured copy bandwidth.
add_executable(gpu_bench ${PROJECT_SOURCE_DIR}/bench/gpu_bench.cpp)
target_link_libraries(gpu_bench PRIVATE pstac_cuda pstac_options)

# Bonded-avatar benchmark (bench/bond_bench.cpp): a bonded block's steps/s on the GPU and on one
# CPU core in the same run.
add_executable(bond_bench ${PROJECT_SOURCE_DIR}/bench/bond_bench.cpp)
target_link_libraries(bond_bench PRIVATE pstac_cuda pstac_dem pstac_options)
