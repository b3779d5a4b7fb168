# GPU tests: built wherever CUDA is, run only where a GPU is (exit 77 = skipped otherwise).
add_executable(test_cuda_contacts test_cuda_contacts.cpp)
target_link_libraries(test_cuda_contacts PRIVATE pstac_cuda pstac_options)
add_test(NAME gpu/contact_force_agreement COMMAND test_cuda_contacts)

add_executable(test_device_neighbors test_device_neighbors.cpp)
target_link_libraries(test_device_neighbors PRIVATE pstac_cuda pstac_options)
add_test(NAME gpu/neighbor_list_brute_force COMMAND test_device_neighbors)

add_executable(test_device_halo test_device_halo.cpp)
target_link_libraries(test_device_halo PRIVATE pstac_cuda pstac_options)
add_test(NAME gpu/halo_pack_unpack COMMAND test_device_halo)

add_executable(test_device_agreement test_device_agreement.cpp)
target_link_libraries(test_device_agreement PRIVATE pstac_cuda pstac_dem pstac_options)
add_test(NAME gpu/cpu_gpu_agreement COMMAND test_device_agreement)

# The decomposed path on 1 and 2 ranks (ranks share the visible GPUs).
add_executable(test_device_decomposed test_device_decomposed.cpp)
target_link_libraries(test_device_decomposed PRIVATE pstac_cuda pstac_dem pstac_options)
foreach(n 1 2)
  add_test(NAME gpu/decomposed_${n}_ranks
           COMMAND ${PSTAC_MPIEXEC} -n ${n} $<TARGET_FILE:test_device_decomposed>)
  set_tests_properties(gpu/decomposed_${n}_ranks PROPERTIES ENVIRONMENT "${PSTAC_TEST_ENV}")
endforeach()

# Moving meshes on the device (select_backend's stepper) against the CPU's MeshBody.
add_executable(test_device_mesh test_device_mesh.cpp)
target_link_libraries(test_device_mesh PRIVATE pstac_cuda pstac_scenarios pstac_mesh pstac_options)
target_include_directories(test_device_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME gpu/cpu_gpu_mesh_agreement COMMAND test_device_mesh)

add_executable(test_device_pour test_device_pour.cpp)
target_link_libraries(test_device_pour PRIVATE pstac_cuda pstac_scenarios pstac_options)
target_include_directories(test_device_pour PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME gpu/cpu_gpu_pour_agreement COMMAND test_device_pour)

# Bonded grains on the device (DeviceDem::set_bonds) against dem::BondSet.
add_executable(test_device_bonds test_device_bonds.cpp)
target_link_libraries(test_device_bonds PRIVATE pstac_cuda pstac_dem pstac_options)
target_include_directories(test_device_bonds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME gpu/cpu_gpu_bond_agreement COMMAND test_device_bonds)

set_tests_properties(gpu/contact_force_agreement gpu/neighbor_list_brute_force
                     gpu/halo_pack_unpack gpu/cpu_gpu_agreement gpu/decomposed_1_ranks
                     gpu/decomposed_2_ranks gpu/cpu_gpu_mesh_agreement gpu/cpu_gpu_pour_agreement
                     gpu/cpu_gpu_bond_agreement
                     PROPERTIES LABELS "gpu;unit" SKIP_RETURN_CODE 77)
