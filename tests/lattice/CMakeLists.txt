# Solver tests (lem_solver): they bring their own main (MPI + TrilinosScope).
forcechain_test(NAME test_solver SOURCES test_solver.cpp test_solver_main.cpp
                LIBS forcechain_lattice LABEL unit NO_GTEST_MAIN)
forcechain_test(NAME test_solver_verification SOURCES test_solver_verification.cpp test_solver_main.cpp
                LIBS forcechain_lattice LABEL verification NO_GTEST_MAIN)
# 3D: the patch test, FCC moduli and Love–Weber on the lattices of mesh/lattice_builder.h.
forcechain_test(NAME test_solver_3d SOURCES test_solver_3d.cpp test_solver_main.cpp
                LIBS forcechain_lattice forcechain_mesh LABEL verification NO_GTEST_MAIN)
forcechain_test(NAME test_solver_mpi SOURCES test_solver_mpi.cpp test_solver_main.cpp
                LIBS forcechain_lattice LABEL mpi NP 2 NO_GTEST_MAIN)
# Elements, moduli, post-processing and contact forces (Eigen reference solver: reference_solver.h).
forcechain_test(NAME test_elements SOURCES test_elements.cpp LIBS forcechain_lattice LABEL unit)
forcechain_test(NAME test_elements_3d SOURCES test_elements_3d.cpp LIBS forcechain_lattice LABEL unit)
forcechain_test(NAME test_node_block_matrix SOURCES test_node_block_matrix.cpp LIBS forcechain_lattice
                LABEL unit)
forcechain_test(NAME test_moduli SOURCES test_moduli.cpp LIBS forcechain_lattice LABEL verification)
forcechain_test(NAME test_postprocess SOURCES test_postprocess.cpp LIBS forcechain_lattice LABEL verification)
forcechain_test(NAME test_contact_forces SOURCES test_contact_forces.cpp LIBS forcechain_lattice LABEL unit)
forcechain_test(NAME test_series_bond SOURCES test_series_bond.cpp LIBS forcechain_lattice LABEL unit)
forcechain_test(NAME test_particle_coarse_space SOURCES test_particle_coarse_space.cpp
                LIBS forcechain_lattice LABEL unit)
