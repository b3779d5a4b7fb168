# Finds pstac's dependencies the way each package documents it; optional ones set PSTAC_HAVE_*.
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# HDF5: the openmpi flavour on Debian; serial HDF5 is accepted (the GPU machine has it).
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT DEFINED HDF5_IS_PARALLEL)
  set(HDF5_IS_PARALLEL FALSE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

# LBFGS++ (header-only; Debian's liblbfgspp-dev): L-BFGS for the surrogate network and the
# Gaussian process' hyper-parameters. The GPU machine's copy is unpacked into .deps/root.
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h HINTS ${PROJECT_SOURCE_DIR}/.deps/root/usr/include)
if(NOT LBFGSPP_INCLUDE_DIR)
  message(FATAL_ERROR "pstac: LBFGS++ (LBFGS.h) not found: install Debian's liblbfgspp-dev "
                      "(scripts/setup does)")
endif()
add_library(pstac_lbfgspp INTERFACE)
target_include_directories(pstac_lbfgspp SYSTEM INTERFACE ${LBFGSPP_INCLUDE_DIR})

set(PSTAC_HAVE_METIS OFF)
if(PSTAC_ENABLE_METIS)
  find_path(METIS_INCLUDE_DIR metis.h)
  find_library(METIS_LIBRARY metis)
  if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
    add_library(pstac_metis INTERFACE)
    target_include_directories(pstac_metis INTERFACE ${METIS_INCLUDE_DIR})
    target_link_libraries(pstac_metis INTERFACE ${METIS_LIBRARY})
    set(PSTAC_HAVE_METIS ON)
  else()
    message(STATUS "pstac: METIS not found; decomposition falls back to recursive bisection")
  endif()
endif()

set(PSTAC_HAVE_PETSC OFF)
if(PSTAC_ENABLE_PETSC)
  pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
  if(PETSC_FOUND)
    set(PSTAC_HAVE_PETSC ON)
  else()
    message(STATUS "pstac: PETSc not found; the CFD module is off")
  endif()
endif()

# CUDA: compiled wherever nvcc exists so that CI catches CUDA build errors.
set(PSTAC_HAVE_CUDA OFF)
if(PSTAC_ENABLE_CUDA)
  include(CheckLanguage)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90) # H100/H200; keeps nvcc time low on CI
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17) # CMake 3.25 knows no CUDA20 flags for nvcc; kernels need 17
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(PSTAC_HAVE_CUDA ON)
  else()
    message(STATUS "pstac: no CUDA compiler; the CUDA backend is off")
  endif()
endif()

if(PSTAC_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  set(PSTAC_CATCH2_MAJOR ${Catch2_VERSION_MAJOR})
endif()
