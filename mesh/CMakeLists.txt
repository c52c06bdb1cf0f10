find_package(CGAL REQUIRED)
add_library(forcechain_mesh lattice_geometry.cpp)
target_link_libraries(forcechain_mesh PUBLIC forcechain_core PRIVATE CGAL::CGAL)
