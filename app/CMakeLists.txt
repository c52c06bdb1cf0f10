# The stages use deal.II's ParameterHandler only; they link its base library target.
add_library(forcechain_app_stages
  parameters.cpp packing_stage.cpp lattice_stage.cpp lem_stage.cpp analysis_stage.cpp output_stage.cpp
  md_stage.cpp granular_stage.cpp fem_stage.cpp calibration_stage.cpp compare_stage.cpp pipeline.cpp verify.cpp
  verify_composite.cpp verify_distributions.cpp)
target_link_libraries(forcechain_app_stages PUBLIC forcechain_core forcechain_mesh forcechain_lattice
  forcechain_io forcechain_analysis forcechain_dem forcechain_coupling MPI::MPI_CXX)
target_include_directories(forcechain_app_stages SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(forcechain_app_stages PRIVATE ${DEAL_II_TARGET_RELEASE})
target_compile_definitions(forcechain_app_stages PRIVATE FORCECHAIN_VERSION="${PROJECT_VERSION}"
  FORCECHAIN_VERIFY_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/verify_plots.py")

add_executable(forcechain main.cpp)
forcechain_use_allocator(forcechain)
target_link_libraries(forcechain PRIVATE forcechain_app_stages OpenMP::OpenMP_CXX)
target_include_directories(forcechain SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(forcechain PRIVATE
  FORCECHAIN_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/forcechain_report.py")
