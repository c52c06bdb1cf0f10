# The deal.II continuum model (coupling/fem_elasticity): closed forms, orders, MPI.
forcechain_test(NAME test_fem_elasticity SOURCES test_fem_elasticity.cpp test_fem_main.cpp
                LIBS forcechain_coupling LABEL verification NO_GTEST_MAIN)
forcechain_test(NAME test_fem_mpi SOURCES test_fem_mpi.cpp test_fem_main.cpp
                LIBS forcechain_coupling LABEL mpi NP 2 NO_GTEST_MAIN)
