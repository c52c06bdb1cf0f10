// The stiff and extreme suite (scenes/verify/, issue 5) in its quick form: stiffness contrast
// k^p/k^m ∈ {1, 10^2, 10^4, 10^6} and matrix fraction ρ^m ∈ {0.001, 0.01, 0.1, pore-filling} on
// the quickstart's packing, the regular (cocircular) and an unsaturated (near-degenerate)
// lattice, and a size span of 0.96 (with a floating piece removed). Each must converge with its
// iterations reported and its node stresses balancing the top reaction to 1e-4, the LEM's default
// Stress balance tolerance (the check solves again to a tighter tolerance where the residual hid
// unbalanced forces: at 10^6, 1.7e-3 after a 1e-8 residual from zero, 3e-5 from the affine
// start).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "command_runner.h"
#include "core/summary.h"
#include "extreme_case.h"

namespace fs = std::filesystem;

class ExtremeCase : public ::testing::TestWithParam<const char*> {};

TEST_P(ExtremeCase, ConvergesAndBalancesTheTopReaction) {
  const std::string scene = GetParam();
  forcechain::Summary s;
  forcechain::test::expect_converged_and_balanced(scene, s);
  if (HasFatalFailure()) return;
  // The wide size span cuts one bridge-less piece of 14 nodes loose at the crop: removed.
  if (scene == "size-span-0.96") {
    EXPECT_GE(s.number("lattice.floating_clusters"), 1);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Suite, ExtremeCase,
    ::testing::Values("stiff-contrast-1", "stiff-contrast-1e2", "stiff-contrast-1e4",
                      "stiff-contrast-1e6", "matrix-0.001", "matrix-0.01", "matrix-0.1",
                      "matrix-fill", "lattice-regular", "lattice-unsaturated", "size-span-0.96"),
    [](const auto& info) { return forcechain::test::test_name_of(info.param); });

TEST(ExtremeCaseResolve, TightStressBalanceIsReachedFromTheFirstSolution) {
  // Contrast 10^6 with a Stress balance tolerance of 1e-6: the 1e-8 solve leaves 3e-5, so the
  // stage solves again to a tighter tolerance, starting from that solution, and meets it;
  // lem.iterations counts both solves.
  const fs::path out = forcechain::test::fresh_test_dir("tight-balance");
  const auto r = forcechain::test::run_forcechain(
      "run " + std::string(TEST_SCENES) + "/tight-stress-balance.prm --output " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = forcechain::Summary::from_json(forcechain::test::read_text(out / "summary.json"));
  EXPECT_GE(s.number("lem.stress_balance_resolves"), 1);
  EXPECT_LT(s.number("lem.mean_vs_boundary_stress_error"), 1e-6);
  EXPECT_LT(s.number("lem.final_tolerance"), 1e-8);
  EXPECT_NE(r.err.find("from the given solution"), std::string::npos) << r.err;
  fs::remove_all(out);
}

TEST(ExtremeCaseFailure, UnreachableStressBalanceExitsWithCodeThreeAndItsFigures) {
  const fs::path out = forcechain::test::fresh_test_dir("unreachable-balance");
  const auto r = forcechain::test::run_forcechain("run " + std::string(TEST_SCENES) +
                                                  "/unreachable-stress-balance.prm --output " +
                                                  out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("Stress balance tolerance"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  fs::remove_all(out);
}

// The unsaturated lattice (3 tries per point) asked to conform to the pores: its holes are
// wider than the two spacings within which the images are placed, so its cells cannot end at
// the outline: exit 2 naming what to set, and no output.
TEST(ExtremeCaseFailure, AnUnsaturatedLatticeCannotConformToThePores) {
  const fs::path out = forcechain::test::fresh_test_dir("unsaturated-conforming");
  std::string text =
      forcechain::test::read_text(fs::path(SHIPPED_SCENES) / "verify/lattice-unsaturated.prm");
  const std::string cut = "set Pore boundaries            = cut";
  const auto at = text.find(cut);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, cut.size(), "set Pore boundaries            = conforming");
  fs::create_directories(out);
  std::ofstream(out / "scene.prm") << text;
  const auto r = forcechain::test::run_forcechain(
      "run " + (out / "scene.prm").string() + " --output " + (out / "run").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("Maximum consecutive failures"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Pore boundaries = cut"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "run" / "summary.json"));
  fs::remove_all(out);
}

// MD at the time-step limit (scenes/verify/md-timestep-limit.prm, dt = 0.1·√(m_min/k_n)): the
// compaction converges, and its packing is that of the default step (0.05) to what a chaotic
// compaction allows (measured: φ 0.8428 against 0.8412, z 3.85 against 3.97).
TEST(ExtremeCaseMd, TimeStepAtTheLimitConvergesToTheDefaultStepsPacking) {
  const std::string scene = std::string(SHIPPED_SCENES) + "/verify/md-timestep-limit.prm";
  const fs::path out = forcechain::test::fresh_test_dir("extreme-md-limit");
  const auto r =
      forcechain::test::run_forcechain("run " + scene + " --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto limit =
      forcechain::Summary::from_json(forcechain::test::read_text(out / "summary.json"));
  EXPECT_DOUBLE_EQ(limit.number("md.time_step_factor"), 0.1);
  // The same scene at the default step, written next to the output.
  std::string text = forcechain::test::read_text(scene);
  const std::string entry = "set Time step factor           = 0.1";
  ASSERT_NE(text.find(entry), std::string::npos);
  text.replace(text.find(entry), entry.size(), "set Time step factor           = 0.05");
  const fs::path half_scene = out.string() + "-half.prm";
  {
    std::ofstream f(half_scene);
    f << text;
  }
  const fs::path half_out = out.string() + "-half";
  const auto h = forcechain::test::run_forcechain("run " + half_scene.string() + " --output " +
                                                  half_out.string() + " --quiet");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const auto half =
      forcechain::Summary::from_json(forcechain::test::read_text(half_out / "summary.json"));
  EXPECT_NEAR(limit.number("md.solid_fraction") / half.number("md.solid_fraction"), 1, 5e-3);
  EXPECT_NEAR(limit.number("md.coordination") / half.number("md.coordination"), 1, 0.05);
  EXPECT_LT(limit.number("md.steps"), half.number("md.steps"));
  fs::remove_all(out);
  fs::remove_all(half_out);
  fs::remove(half_scene);
}
