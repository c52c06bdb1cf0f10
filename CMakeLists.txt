cmake_minimum_required(VERSION 3.20)
project(forcechain VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the users' runs and the benchmarks are what the build is for.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FORCECHAIN_TESTS "Build the tests" ON)
option(FORCECHAIN_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# One library per module; dependencies point one way (design.md).
add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(lattice)
add_subdirectory(dem)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(coupling)
add_subdirectory(app)

if(FORCECHAIN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(cmake/ForcechainTest.cmake)
  add_subdirectory(tests)
endif()
if(FORCECHAIN_BENCH)
  add_subdirectory(bench)
endif()
