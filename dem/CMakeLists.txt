# Particles, contact laws, neighbour search, integrators (design.md: core only).
# Sources appear here as they land; a listed file that does not exist yet is skipped.
set(dem_sources)
foreach(source contact_geometry.cpp normal_laws.cpp tangential_spring.cpp
               rolling_resistance.cpp cohesive_bond.cpp capillary.cpp materials.cpp
               neighbour_search.cpp particle_state.cpp walls.cpp cell_boundary.cpp
               md_integrator.cpp md_forces.cpp md_sample.cpp md_protocols.cpp md_bonds.cpp
               md_capillary.cpp cd_problem.cpp cd_delassus.cpp cd_local_solver.cpp
               cd_gauss_seidel.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND dem_sources ${source})
  endif()
endforeach()
add_library(forcechain_dem ${dem_sources})
# OpenMP: the threaded MD pair loop (md_forces.cpp; results do not depend on threads).
target_link_libraries(forcechain_dem PUBLIC forcechain_core OpenMP::OpenMP_CXX)
if(FORCECHAIN_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FORCECHAIN_HAS_MARCH_NATIVE)
  if(FORCECHAIN_HAS_MARCH_NATIVE)
    target_compile_options(forcechain_dem PRIVATE -march=native)
  endif()
endif()
# sqrt in the SIMD pair block (md_pair_block.h) vectorises only without errno.
target_compile_options(forcechain_dem PRIVATE -fno-math-errno)
