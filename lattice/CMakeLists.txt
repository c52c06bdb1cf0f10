# The lattice module sees the mesh types (header-only) but not the mesh library.
add_library(forcechain_lattice bond_stiffness.cpp)
target_link_libraries(forcechain_lattice PUBLIC forcechain_core MPI::MPI_CXX)
