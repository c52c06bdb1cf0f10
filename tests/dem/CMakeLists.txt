# Tests of the DEM contact laws (physics.md §3, §5): closed forms, 2D and 3D.
forcechain_test(NAME test_dem_normal_laws SOURCES test_normal_laws.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_tangential_spring SOURCES test_tangential_spring.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_capillary SOURCES test_capillary.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_cohesive_bond SOURCES test_cohesive_bond.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_law_parameters SOURCES test_law_parameters.cpp
                LIBS forcechain_dem LABEL unit)

# Neighbour search (dem/neighbour_search): against brute force, rebuild criterion, cost.
forcechain_test(NAME test_dem_neighbour_search SOURCES test_neighbour_search.cpp
                LIBS forcechain_dem LABEL unit)

# MD integrator (dem/md_integrator, particle_state, walls): collisions, energy, walls, periodic.
forcechain_test(NAME test_dem_md_collision SOURCES test_md_collision.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_md_energy SOURCES test_md_energy.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_md_incline SOURCES test_md_incline.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_md_dissipation SOURCES test_md_dissipation.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_md_boundaries SOURCES test_md_boundaries.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_md_pair_block SOURCES test_md_pair_block.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_md_threads SOURCES test_md_threads.cpp
                LIBS forcechain_dem LABEL unit)

# The cell and boundary that every granular method advances (dem/cell_boundary).
forcechain_test(NAME test_dem_cell_boundary SOURCES test_cell_boundary.cpp
                LIBS forcechain_dem LABEL unit)

# MD protocols and sample control (dem/md_protocols, md_sample).
forcechain_test(NAME test_dem_md_protocols SOURCES test_md_protocols.cpp
                LIBS forcechain_dem LABEL verification)
# The sample and protocols on a system that is not MD (dem/granular_system).
forcechain_test(NAME test_dem_granular_sample SOURCES test_granular_sample.cpp
                LIBS forcechain_dem LABEL unit)

# Cohesive bonds and capillary bridges in MD runs (dem/md_bonds, md_capillary; physics.md §3, §5).
forcechain_test(NAME test_dem_md_bonds SOURCES test_md_bonds.cpp
                LIBS forcechain_dem LABEL verification)
forcechain_test(NAME test_dem_md_capillary SOURCES test_md_capillary.cpp
                LIBS forcechain_dem LABEL verification)

# Contact dynamics' numerical core (dem/cd_*; physics.md §4): the Delassus operator, the exact
# one-contact solver, nonlinear Gauss–Seidel, and Siconos as the independent oracle.
forcechain_test(NAME test_dem_cd_delassus SOURCES test_cd_delassus.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_cd_local_solver SOURCES test_cd_local_solver.cpp
                LIBS forcechain_dem LABEL unit)
forcechain_test(NAME test_dem_cd_gauss_seidel SOURCES test_cd_gauss_seidel.cpp
                LIBS forcechain_dem LABEL verification)
# Siconos must be there (the configure fails without it, CMakeLists.txt): this test is the
# oracle, not an option.
forcechain_test(NAME test_dem_cd_siconos SOURCES test_cd_siconos.cpp
                LIBS forcechain_dem Siconos::numerics LABEL verification)
