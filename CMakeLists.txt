cmake_minimum_required(VERSION 3.25)
project(flotsam VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the solver is unusable unoptimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLOTSAM_NATIVE "Optimise for the build machine's CPU" OFF)
option(FLOTSAM_TESTS "Build the test suite" ON)
option(FLOTSAM_FUZZ "Build the scene loader's libFuzzer target (clang; the fuzz preset)" OFF)

# All dependencies come from Debian 12 packages; nothing is downloaded.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)

# CHOLMOD (SuiteSparse) has no CMake config in Debian 12.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(cholmod_dep INTERFACE)
target_include_directories(cholmod_dep INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cholmod_dep INTERFACE ${CHOLMOD_LIBRARY})

add_library(flotsam_warnings INTERFACE)
target_compile_options(flotsam_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${FLOTSAM_NATIVE}>:-march=native>)

add_subdirectory(fluid)
add_subdirectory(bodies)
add_subdirectory(src)
add_subdirectory(bench)
if(FLOTSAM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLOTSAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
