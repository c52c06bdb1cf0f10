# The lattice module reads the lattice's types from core (core/lattice_geometry.h), not mesh.
# Trilinos stays private and inside trilinos_solve.cpp (design.md: no heavy headers in public ones).
find_package(Trilinos 13.2 REQUIRED COMPONENTS Tpetra Belos MueLu Amesos2 Teuchos)

add_library(forcechain_lattice lem_solver.cpp trilinos_solve.cpp muelu_preconditioner.cpp
            fine_level.cpp node_block_matrix.cpp particle_coarse_space.cpp)
# Element and post-processing sources (a colleague's), added once they exist.
foreach(source bond_stiffness.cpp series_bond.cpp frame_beam.cpp facet_spring.cpp postprocess.cpp contact_forces.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    target_sources(forcechain_lattice PRIVATE ${source})
  endif()
endforeach()
target_link_libraries(forcechain_lattice PUBLIC forcechain_core MPI::MPI_CXX)
target_include_directories(forcechain_lattice SYSTEM PRIVATE ${Trilinos_INCLUDE_DIRS} ${Trilinos_TPL_INCLUDE_DIRS})
target_link_libraries(forcechain_lattice PRIVATE ${Trilinos_LIBRARIES} ${Trilinos_TPL_LIBRARIES})
# The node-block kernels (the fine level of the LEM solve) for the building machine's CPU, as
# the MD pair loop (dem/CMakeLists.txt): FMA and wider vectors shorten the memory-bound
# products further (bench/README.md, "LEM size series").
if(FORCECHAIN_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FORCECHAIN_HAS_MARCH_NATIVE)
  if(FORCECHAIN_HAS_MARCH_NATIVE)
    set_source_files_properties(node_block_matrix.cpp PROPERTIES COMPILE_OPTIONS -march=native)
  endif()
endif()
