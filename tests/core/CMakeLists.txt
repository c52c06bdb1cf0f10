find_package(nlohmann_json 3 REQUIRED)

forcechain_test(NAME test_core_values
  SOURCES size_distribution_test.cpp packing_test.cpp contact_network_test.cpp summary_test.cpp
  LIBS forcechain_core nlohmann_json::nlohmann_json
  LABEL unit)

forcechain_test(NAME test_core_packing_generation
  SOURCES packing_generation_test.cpp
  LIBS forcechain_core
  LABEL unit)

forcechain_test(NAME test_core_sphere_deposition
  SOURCES sphere_deposition_test.cpp
  LIBS forcechain_core
  LABEL unit)
