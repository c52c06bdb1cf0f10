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
# Position-independent code (for the io module's shared library) makes GCC assume that any
# global function may be interposed at load time, so it inlines none of them, not even a
# one-line accessor called from the same file. Nothing here relies on interposition.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

# The MD pair loop (dem/) is compiled for the building machine's CPU: FMA and the wider
# registers cut its instructions per contact by a quarter (bench/README.md). Off for a
# binary that must run on other CPUs. Every target pins Eigen's static alignment to 16
# bytes, so that Eigen objects have one layout in code built with and without AVX.
option(FORCECHAIN_NATIVE "Compile the MD module with -march=native" ON)
add_compile_definitions(EIGEN_MAX_STATIC_ALIGN_BYTES=16)

# The executables (forcechain and the Poisson baseline, alike) allocate through jemalloc on
# transparent huge pages: page faults were a quarter of a large LEM run with glibc's malloc
# on 4 KiB pages (core/allocator.cpp, bench/README.md).
option(FORCECHAIN_JEMALLOC "Link the executables with jemalloc on transparent huge pages" ON)
if(FORCECHAIN_JEMALLOC)
  find_library(FORCECHAIN_JEMALLOC_LIBRARY NAMES jemalloc)
  find_path(FORCECHAIN_JEMALLOC_INCLUDE jemalloc/jemalloc.h)
  if(NOT FORCECHAIN_JEMALLOC_LIBRARY OR NOT FORCECHAIN_JEMALLOC_INCLUDE)
    message(FATAL_ERROR "jemalloc not found (Debian: libjemalloc-dev; scripts/install-deps "
                        "installs it), or configure with -DFORCECHAIN_JEMALLOC=OFF")
  endif()
endif()
# Compiles core/allocator.cpp into an executable (jemalloc reads its configuration from the
# executable's `malloc_conf`, so it cannot live in a library) and links the allocator.
function(forcechain_use_allocator target)
  target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/allocator.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  if(FORCECHAIN_JEMALLOC)
    target_compile_definitions(${target} PRIVATE FORCECHAIN_JEMALLOC)
    target_include_directories(${target} SYSTEM PRIVATE ${FORCECHAIN_JEMALLOC_INCLUDE})
    target_link_libraries(${target} PRIVATE ${FORCECHAIN_JEMALLOC_LIBRARY})
  endif()
endfunction()

# deal.II (coupling/ and the app's scene parser) found once here, so that its imported target
# is known in every directory that links a library using it (tests/coupling among them).
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG})  # the imported target deal.ii with its dependencies (TBB, ...)

# Siconos' numerics (frictional contact solvers): the independent oracle of the contact-dynamics
# tests and the baseline of bench_cd_siconos, never a dependency of a module (design.md).
if(FORCECHAIN_TESTS OR FORCECHAIN_BENCH)
  find_path(SICONOS_NUMERICS_INCLUDE_DIR FrictionContactProblem.h PATH_SUFFIXES siconos/numerics)
  find_library(SICONOS_NUMERICS_LIBRARY NAMES siconos_numerics)
  if(NOT SICONOS_NUMERICS_INCLUDE_DIR OR NOT SICONOS_NUMERICS_LIBRARY)
    message(FATAL_ERROR "Siconos numerics not found (Debian: libsiconos-numerics-dev; "
                        "scripts/install-deps installs it): the contact-dynamics tests check "
                        "against it, or configure with -DFORCECHAIN_TESTS=OFF -DFORCECHAIN_BENCH=OFF")
  endif()
  get_filename_component(SICONOS_INCLUDE_DIR ${SICONOS_NUMERICS_INCLUDE_DIR} DIRECTORY)
  add_library(Siconos::numerics UNKNOWN IMPORTED)
  set_target_properties(Siconos::numerics PROPERTIES
    IMPORTED_LOCATION ${SICONOS_NUMERICS_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES "${SICONOS_NUMERICS_INCLUDE_DIR};${SICONOS_INCLUDE_DIR}")
endif()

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
