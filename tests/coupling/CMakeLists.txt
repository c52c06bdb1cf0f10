# The deal.II continuum model (coupling/fem_elasticity): closed forms, orders, MPI.
forcechain_test(NAME test_fem_elasticity SOURCES test_fem_elasticity.cpp test_fem_main.cpp
                LIBS forcechain_coupling LABEL verification NO_GTEST_MAIN)
forcechain_test(NAME test_fem_mpi SOURCES test_fem_mpi.cpp test_fem_main.cpp
                LIBS forcechain_coupling LABEL mpi NP 2 NO_GTEST_MAIN)
# The lattice calibration's patch tests (coupling/lattice_calibration): closed forms.
forcechain_test(NAME test_lattice_calibration SOURCES test_lattice_calibration.cpp
                ../lattice/test_solver_main.cpp LIBS forcechain_coupling LABEL verification
                NO_GTEST_MAIN)
# The continuum on a given mesh with per-cell materials (the composite): layered closed forms.
forcechain_test(NAME test_fem_composite SOURCES test_fem_composite.cpp test_fem_main.cpp
                LIBS forcechain_coupling LABEL verification NO_GTEST_MAIN)
