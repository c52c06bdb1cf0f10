find_package(CGAL REQUIRED)
add_library(forcechain_mesh composite_mesh.cpp lattice_builder.cpp lattice_builder_3d.cpp lattice_compaction.cpp phase_geometry_2d.cpp phase_geometry_3d.cpp phase_labelling.cpp random_sequential_addition.cpp solid_domain.cpp)
# CGAL stays private: the public headers are plain data and declarations (design.md).
target_link_libraries(forcechain_mesh PUBLIC forcechain_core PRIVATE CGAL::CGAL)
