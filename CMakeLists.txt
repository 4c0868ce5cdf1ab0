cmake_minimum_required(VERSION 3.25)
project(sekiryu VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEKIRYU_CUDA "Build the CUDA backend (AUTO finds nvcc)" AUTO)
set(SEKIRYU_CUDA "AUTO" CACHE STRING "ON, OFF or AUTO")
option(SEKIRYU_WERROR "Treat warnings as errors" OFF)
option(SEKIRYU_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SEKIRYU_TESTS "Build the tests" ON)
# CPU instruction set for the particle loops: "native" for the machine that builds, or e.g.
# "x86-64-v3" (AVX2 + FMA) for binaries that travel; empty for the compiler default.
set(SEKIRYU_CPU_ARCH "native" CACHE STRING "value for -march (empty: compiler default)")

if(SEKIRYU_CUDA STREQUAL "AUTO")
  include(CheckLanguage)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(SEKIRYU_CUDA ON)
  else()
    set(SEKIRYU_CUDA OFF)
  endif()
endif()
if(SEKIRYU_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)  # CMake 3.25 has no CUDA20 flags for nvcc; the device code is C++17
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  find_package(CUDAToolkit REQUIRED)
endif()
message(STATUS "sekiryu: CUDA backend ${SEKIRYU_CUDA}")

find_package(OpenMP REQUIRED COMPONENTS CXX)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json REQUIRED)
# Geodata (GDAL: `prepare`, rasters, extents). OFF builds the solver's run path alone
# (CUDA, HDF5 and header-only libraries), e.g. for a GPU machine without Debian packages.
option(SEKIRYU_GEO "Build libterrain and the GDAL products" ON)
if(SEKIRYU_GEO)
  find_package(GDAL CONFIG QUIET)
  if(NOT GDAL_FOUND)
    find_package(GDAL REQUIRED)
  endif()
endif()

add_library(sekiryu_warnings INTERFACE)
target_compile_options(sekiryu_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wno-unknown-pragmas>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${SEKIRYU_WERROR}>>:-Werror>
  $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<BOOL:${SEKIRYU_WERROR}>>:-Werror=all-warnings>)
if(SEKIRYU_CPU_ARCH)
  target_compile_options(sekiryu_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-march=${SEKIRYU_CPU_ARCH}>
                                                    $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-march=${SEKIRYU_CPU_ARCH}>)
endif()
if(SEKIRYU_SANITIZE)
  target_compile_options(sekiryu_warnings INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all>)
  target_link_options(sekiryu_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(libsim)
add_subdirectory(libpost)
if(SEKIRYU_GEO)
  add_subdirectory(libterrain)
endif()
add_subdirectory(apps/sekiryu)

if(SEKIRYU_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
