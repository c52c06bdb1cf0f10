// The stiff and extreme suite in 3D (scenes/verify/3d-*.prm), as the 2D one in
// test_extreme_cases.cpp, on a small cemented packing of spheres (31 kept, about 5500 random
// lattice nodes): stiffness contrast k^p/k^m ∈ {1, 10^2, 10^4, 10^6}, matrix fraction
// ρ^m ∈ {0.001, 0.01, 0.1, pore-filling}, the FCC (cospherical) and an unsaturated lattice, and
// a size span of 0.75 (about 14 000 nodes). Each must converge with its iterations reported and
// its node stresses balancing the top reaction to 1e-4, the LEM's default Stress balance
// tolerance: Σ_a V^a σ^a = Σ_a x_a ⊗ F_a for an equilibrated lattice, so the difference is the
// force the solve left unbalanced.
#include <gtest/gtest.h>

#include <string>

#include "extreme_case.h"

class ExtremeCase3d : public ::testing::TestWithParam<const char*> {};

TEST_P(ExtremeCase3d, ConvergesAndBalancesTheTopReaction) {
  const std::string scene = GetParam();
  forcechain::Summary s;
  forcechain::test::expect_converged_and_balanced(scene, s);
  if (HasFatalFailure()) return;
  // At ρ^m = 0.01 the bottom node nearest the (x min, y min) edge lies in a sphere's cap of 4
  // nodes bonded to nothing else: the corner moves to the loaded piece (anchored at the cap,
  // every other piece floated and the top set was empty: exit 2).
  if (scene == "3d-matrix-0.01") {
    EXPECT_TRUE(s.boolean("lattice.corner_moved_to_loaded_piece"));
    EXPECT_GT(s.number("lattice.nodes"), 5000);
  }
}

INSTANTIATE_TEST_SUITE_P(Suite, ExtremeCase3d,
                         ::testing::Values("3d-stiff-contrast-1", "3d-stiff-contrast-1e2",
                                           "3d-stiff-contrast-1e4", "3d-stiff-contrast-1e6",
                                           "3d-matrix-0.001", "3d-matrix-0.01", "3d-matrix-0.1",
                                           "3d-matrix-fill", "3d-lattice-fcc",
                                           "3d-lattice-unsaturated", "3d-size-span-0.75"),
                         [](const auto& info) {
                           return forcechain::test::test_name_of(info.param);
                         });
