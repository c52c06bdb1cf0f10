find_package(nlohmann_json 3 REQUIRED)
add_library(forcechain_core
  vec.cpp packing.cpp contact_network.cpp size_distribution.cpp progress.cpp summary.cpp
  atomic_file.cpp packing_generation.cpp sphere_deposition.cpp lattice_geometry.cpp md_state.cpp memory.cpp)
target_include_directories(forcechain_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forcechain_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
