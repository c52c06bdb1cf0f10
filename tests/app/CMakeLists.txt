# End-to-end tests of the forcechain command: exit codes, messages, files written.
forcechain_test(NAME test_app_command SOURCES test_command.cpp LIBS forcechain_core LABEL verification)
add_dependencies(test_app_command forcechain)
target_compile_definitions(test_app_command PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>"
  TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  MPIEXEC="${MPIEXEC_EXECUTABLE}")
if(FORCECHAIN_JEMALLOC)
  target_compile_definitions(test_app_command PRIVATE FORCECHAIN_JEMALLOC)
endif()

# This test starts mpirun itself (serial run, then -np 2), so it is registered by hand.
add_executable(test_app_mpi test_mpi.cpp)
target_link_libraries(test_app_mpi PRIVATE forcechain_core forcechain_io GTest::gtest GTest::gtest_main)
set_target_properties(test_app_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(test_app_mpi forcechain)
target_compile_definitions(test_app_mpi PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>"
  TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_test(NAME test_app_mpi COMMAND test_app_mpi)
set_tests_properties(test_app_mpi PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")

forcechain_test(NAME test_app_two_particles SOURCES test_two_particles.cpp
  LIBS forcechain_core forcechain_io LABEL verification)
add_dependencies(test_app_two_particles forcechain)
target_compile_definitions(test_app_two_particles PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")

forcechain_test(NAME test_app_report SOURCES test_report.cpp LIBS forcechain_core LABEL verification)
add_dependencies(test_app_report forcechain)
target_compile_definitions(test_app_report PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/app/report/forcechain_report.py")

forcechain_test(NAME test_app_md_stage SOURCES test_md_stage.cpp
  LIBS forcechain_core forcechain_io LABEL verification)
add_dependencies(test_app_md_stage forcechain)
target_compile_definitions(test_app_md_stage PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes")

forcechain_test(NAME test_app_fem_stage SOURCES test_fem_stage.cpp LIBS forcechain_core
  LABEL verification SUITES FemStage Verify HomogeneousLimit HomogeneousLimit3D LemAgainstMd
         FemComposite)
add_dependencies(test_app_fem_stage forcechain)
target_compile_definitions(test_app_fem_stage PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes")

forcechain_test(NAME test_app_extreme_cases SOURCES test_extreme_cases.cpp LIBS forcechain_core
  LABEL verification)
add_dependencies(test_app_extreme_cases forcechain)
target_compile_definitions(test_app_extreme_cases PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")

forcechain_test(NAME test_app_extreme_cases_3d SOURCES test_extreme_cases_3d.cpp
  LIBS forcechain_core LABEL verification)
add_dependencies(test_app_extreme_cases_3d forcechain)
target_compile_definitions(test_app_extreme_cases_3d PRIVATE
  FORCECHAIN_BIN="$<TARGET_FILE:forcechain>" SHIPPED_SCENES="${PROJECT_SOURCE_DIR}/scenes")
