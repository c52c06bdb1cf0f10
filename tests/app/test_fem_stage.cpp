// The fem stage as a user runs it: the homogeneous limit of the lattice against the continuum
// (scenes/verify/fem-vs-lem-homogeneous.prm), a traction-loaded box against σ = F/(w t), and
// `forcechain verify --quick` (the fem stage's bad input is in test_command.cpp's list).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command_runner.h"
#include "core/summary.h"

namespace fs = std::filesystem;

namespace {

using Result = forcechain::test::CommandResult;

Result run(const std::string& args) { return forcechain::test::run_forcechain(args); }
fs::path fresh_dir(const std::string& name) {
  return forcechain::test::fresh_test_dir("fem-" + name);
}

forcechain::Summary summary(const fs::path& dir) {
  return forcechain::Summary::from_json(forcechain::test::read_text(dir / "summary.json"));
}

}  // namespace

TEST(FemStage, HomogeneousLatticeAndContinuumAgree) {
  const fs::path out = fresh_dir("homogeneous");
  const auto r = run("run " + std::string(SHIPPED_SCENES) +
                     "/verify/fem-vs-lem-homogeneous.prm --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "fem.vtu"));
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial");
  const auto s = summary(out);
  EXPECT_GE(s.number("fem.iterations"), 1);
  EXPECT_LT(s.number("fem.relative_residual"), 1e-9);
  // Vertical compression of a homogeneous body with ν = 0: σ_yy = −E ε everywhere.
  EXPECT_NEAR(s.number("fem.mean_stress.yy"), -1e9 * 1e-4, 1e-7 * 1e5);
  // The lattice (facet springs, α = 1, one modulus, pores filled) is that body but for the
  // handful of void nodes the bridges leave: its mean σ_yy within 2 % (0.9 % measured) and
  // its node displacements within 5 % (2.3 %) of the continuum's at the same nodes.
  EXPECT_LT(std::abs(s.number("fem.mean_stress_yy_vs_lattice")), 0.02);
  EXPECT_LT(s.number("fem.l2_error_vs_lattice.displacement"), 0.05);
  EXPECT_LT(s.number("fem.l2_error_vs_lattice.stress_yy"), 0.1);
  fs::remove_all(out);
}

TEST(FemStage, UniformTractionGivesForceOverArea) {
  const fs::path out = fresh_dir("traction");
  const auto r = run("run " + std::string(TEST_SCENES) + "/fem-box-traction.prm --output " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "fem.vtu"));
  const auto s = summary(out);
  // F = −1000 N over w t = 0.02 m × 0.005 m: σ_yy = −1e7 Pa; σ_xx = σ_xy = 0 (free sides).
  EXPECT_NEAR(s.number("fem.mean_stress.yy"), -1e7, 1e-6 * 1e7);
  EXPECT_NEAR(s.number("fem.mean_stress.xx"), 0, 1e-6 * 1e7);
  EXPECT_NEAR(s.number("fem.mean_stress.xy"), 0, 1e-6 * 1e7);
  EXPECT_GT(s.number("fem.dofs"), 1000);
  fs::remove_all(out);
}

TEST(Verify, QuickSuiteMeetsEveryCriterionAndWritesItsReport) {
  const fs::path out = fresh_dir("verify");
  const auto r = run("verify --quick --quiet --output " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "report.md", "error_vs_time.png", "error_vs_h.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto s = summary(out);
  EXPECT_TRUE(s.boolean("passed"));
  const auto names = s.strings("cases_run");
  EXPECT_GE(names.size(), 14u);
  for (const auto& name : names) {
    // Every case states what it must show, and met it.
    EXPECT_GT(s.text("cases." + name + ".criterion").size(), 40u) << name;
    EXPECT_TRUE(s.boolean("cases." + name + ".passed")) << name;
  }
  // The figures behind the criteria, read here against the theory directly (a wrong check in
  // the suite would not hide them): the L2 orders of u, 2 for Q1/P1 and 3 for Q2/P2.
  EXPECT_NEAR(s.number("cases.fem-manufactured-q1.observed_rate"), 2, 0.15);
  EXPECT_NEAR(s.number("cases.fem-manufactured-p1.observed_rate"), 2, 0.15);
  EXPECT_NEAR(s.number("cases.fem-manufactured-q2.observed_rate"), 3, 0.15);
  EXPECT_NEAR(s.number("cases.fem-manufactured-p2.observed_rate"), 3, 0.15);
  // The tolerance series levels off at the discretisation error of its mesh, which the
  // resolution series reached at the same mesh (Q2, 4 refinements).
  const auto tolerance = s.numbers("cases.fem-manufactured-q2-tolerance.error");
  const auto resolution = s.numbers("cases.fem-manufactured-q2.error");
  ASSERT_FALSE(tolerance.empty());
  EXPECT_GT(tolerance.front(), 2 * tolerance.back());
  EXPECT_NEAR(tolerance.back(), resolution.back(), 1e-6 * resolution.back());
  // Kirsch's concentration 3S at the hole and the Brazilian disk's centre stress converge at
  // order 2 (point values of a P2/Q2 stress on an isoparametric boundary, and inside).
  EXPECT_GE(s.number("cases.fem-kirsch-q2.observed_rate"), 1.5);
  EXPECT_GE(s.number("cases.fem-brazilian-q2.observed_rate"), 1.5);
  // The elastic collision's restitution error is O(dt³) (only the steps across the kink at
  // δ = 0 err); the damped one's O(dt) (the dashpot sees the half-step velocity).
  EXPECT_NEAR(s.number("cases.md-collision-elastic.observed_rate"), 3, 0.2);
  EXPECT_NEAR(s.number("cases.md-collision-damped.observed_rate"), 1, 0.3);
  // Velocity Verlet's energy error is second order.
  EXPECT_GE(s.number("cases.md-energy-drift.least_squares_rate"), 1.7);
  // The patch test (facet springs α = 1, random lattice) is exact to the solver tolerance.
  const auto patch = s.numbers("cases.lem-patch-random.error");
  const auto tolerances = s.numbers("cases.lem-patch-random.tolerance");
  ASSERT_EQ(patch.size(), tolerances.size());
  for (std::size_t k = 0; k < patch.size(); ++k) EXPECT_LT(patch[k], 1e3 * tolerances[k]);
  // The regular lattice's calibrated E approaches 2E(1+α)/(3+α) at first order in h/L (the
  // contour's missing bonds); its displacements approach the continuum's at an order between
  // that surface effect (1) and its interior consistency (2).
  EXPECT_NEAR(s.number("cases.lem-moduli-triangular.observed_rate"), 1, 0.1);
  const double rate = s.number("cases.lem-vs-fem-bonded-platens.observed_rate");
  EXPECT_GE(rate, 1.0);
  EXPECT_LE(rate, 2.0);
  // The 3D random lattice between bonded platens approaches its calibrated continuum at about
  // first order (its surface layer and its disorder are both of one bond length).
  EXPECT_GE(s.number("cases.lem-vs-fem-3d-bonded-platens.least_squares_rate"), 0.6);
  fs::remove_all(out);
}

TEST(Verify, AFaultPutInOnPurposeFailsItsCasesAfterTheWholeReport) {
  // A modulus 2 % off in the FEM leaves an error of 2 % that no refinement removes: the
  // manufactured series lose their orders. An MD step 2 % longer than the one reported makes
  // the collision's contact time, counted in steps, 2 % off: more than the one step allowed.
  // verify exits 3, and only after writing the whole report, which marks the failed cases.
  struct Fault {
    const char* name;
    std::vector<std::string> broken;
    const char* unreached;  // a case of the other family, which must still pass
  };
  for (const Fault& fault : {Fault{"fem-modulus",
                                   {"fem-manufactured-q1", "fem-manufactured-q2",
                                    "fem-manufactured-p1", "fem-manufactured-p2"},
                                   "md-collision-elastic"},
                             Fault{"md-time-step",
                                   {"md-collision-elastic", "md-collision-damped"},
                                   "fem-manufactured-q1"}}) {
    const fs::path out = fresh_dir(std::string("verify-") + fault.name);
    const auto r =
        run("verify --quick --quiet --output " + out.string() + " --fault " + fault.name);
    EXPECT_EQ(r.exit_code, 3) << fault.name << ": " << r.err;
    EXPECT_NE(r.err.find("failed their criterion"), std::string::npos) << r.err;
    ASSERT_TRUE(fs::exists(out / "report.md")) << fault.name;
    const auto s = summary(out);
    EXPECT_FALSE(s.boolean("passed")) << fault.name;
    const auto failed = s.strings("cases_failed");
    for (const auto& name : fault.broken) {
      EXPECT_NE(std::find(failed.begin(), failed.end(), name), failed.end()) << name;
      EXPECT_FALSE(s.boolean("cases." + name + ".passed")) << name;
    }
    // The cases the fault does not reach still pass (the LEM cases, which none reaches, are
    // not run).
    EXPECT_TRUE(s.boolean(std::string("cases.") + fault.unreached + ".passed")) << fault.name;
    EXPECT_FALSE(s.contains("cases.lem-patch-random.passed")) << fault.name;
    const std::string report = forcechain::test::read_text(out / "report.md");
    EXPECT_NE(report.find(fault.broken.front() + " — FAILED"), std::string::npos) << fault.name;
    fs::remove_all(out);
  }
  EXPECT_EQ(run("verify --quick --quiet --fault no-such-fault").exit_code, 2);
}

// The three homogeneous-limit scenes of scenes/verify as a user runs them: the calibration
// stage's moduli feed the fem stage, and the two methods agree to the figures measured at
// these spacings (README there).
struct HomogeneousScene {
  const char* name;
  double displacement;   // bound on fem.l2_error_vs_lattice.displacement
  double mean_stress;    // bound on fem.mean_stress_vs_lattice
  double poisson_ratio;  // calibration.poisson_ratio expected (±0.01)
};

class HomogeneousLimit : public ::testing::TestWithParam<HomogeneousScene> {};

TEST_P(HomogeneousLimit, CalibratedContinuumMatchesTheLattice) {
  const auto& p = GetParam();
  const fs::path out = fresh_dir(p.name);
  const auto r = run("run " + std::string(SHIPPED_SCENES) + "/verify/" + p.name + ".prm --output " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  EXPECT_NEAR(s.number("calibration.poisson_ratio"), p.poisson_ratio, 0.01);
  EXPECT_NEAR(s.number("fem.youngs_modulus"), s.number("calibration.youngs_modulus"), 1e-6);
  EXPECT_LT(s.number("fem.l2_error_vs_lattice.displacement"), p.displacement);
  EXPECT_LT(s.number("fem.mean_stress_vs_lattice"), p.mean_stress);
  EXPECT_TRUE(fs::exists(out / "fem.vtu"));
  // The stress map carries the continuum and the difference, to colour by in ParaView.
  const std::string cells = forcechain::test::read_text(out / "cells.vtu");
  for (const char* name : {"fem_stress_yy", "stress_yy_minus_fem", "displacement_minus_fem"})
    EXPECT_NE(cells.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  fs::remove_all(out);
}

// Measured: bonded platens 9.0e-4 / 8.7e-3 (ν 0.1999), plate 1.2e-2 / 2.3e-3 (ν 0.233),
// Brazilian 1.7e-2 / 2.1e-2 (ν 0.233).
INSTANTIATE_TEST_SUITE_P(
    Scenes, HomogeneousLimit,
    ::testing::Values(HomogeneousScene{"lem-vs-fem-bonded-platens", 2e-3, 0.015, 0.2},
                      HomogeneousScene{"lem-vs-fem-plate-with-hole", 0.03, 0.025, 0.234},
                      HomogeneousScene{"lem-vs-fem-brazilian", 0.03, 0.035, 0.233}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (auto& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

TEST(HomogeneousLimit3D, CalibratedContinuumMatchesTheLattice) {
  // The 3D scene (unit cube, random lattice at h = 0.1, bonded platens) as a user runs it: the
  // six-state calibration's moduli feed the Q2 hexahedra, the stress map names the vertical
  // σ_zz. The two methods differ by a surface effect of first order in h/L, whose convergence
  // forcechain verify checks (case lem-vs-fem-3d-bonded-platens: ‖Δu‖ ≈ 0.16 h/L, ‖Δσ̄‖ ≈
  // 0.3-0.4 h/L over h = 0.2 … 0.05); here only bounds that a broken coupling exceeds: the
  // continuum with ν = 0 gives ‖Δu‖ = 0.94 h/L, platens holding only the vertical 4.7 h/L.
  const fs::path out = fresh_dir("lem-vs-fem-3d");
  const auto r =
      run("run " + std::string(SHIPPED_SCENES) +
          "/verify/lem-vs-fem-3d-bonded-platens.prm --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  EXPECT_EQ(s.number("dim"), 3);
  EXPECT_EQ(s.numbers("calibration.stiffness_voigt").size(), 36u);
  EXPECT_NEAR(s.number("fem.youngs_modulus"), s.number("calibration.youngs_modulus"), 1e-6);
  EXPECT_NEAR(s.number("fem.poisson_ratio"), s.number("calibration.poisson_ratio"), 1e-12);
  const double h_over_l = 0.1;
  EXPECT_LT(s.number("fem.l2_error_vs_lattice.displacement"), 0.5 * h_over_l);
  EXPECT_LT(s.number("fem.mean_stress_vs_lattice"), h_over_l);
  const std::string cells = forcechain::test::read_text(out / "cells.vtu");
  for (const char* name : {"fem_stress_zz", "stress_zz_minus_fem", "displacement_minus_fem"})
    EXPECT_NE(cells.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  fs::remove_all(out);
}

// LEM against MD on one packing (scenes/verify/lem-vs-md-cemented.prm): the MD's cropped
// sample is numbered back to the packing's particles, so the analysis matches the two networks
// by particle pair in the compare stage (measured: 158 matched, 13 LEM-only, 4 MD-only; Pearson
// 0.894 for the normal forces, 0.835 for the tangential ones). Before, the analysis stopped with
// exit 2 (the MD's indices in the LEM's packing).
TEST(LemAgainstMd, OnePackingTheirContactsMatchAndCorrelate) {
  const fs::path out = fresh_dir("lem-md");
  const auto r = run("run " + std::string(SHIPPED_SCENES) + "/verify/lem-vs-md-cemented.prm" +
                     " --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  EXPECT_TRUE(s.contains("md.particles_renumbered_to_the_packing"));
  const double matched = s.number("compare.lem_md.matched");
  EXPECT_GT(matched, 100);
  EXPECT_LT(s.number("compare.lem_md.unmatched_lem"), 0.2 * matched);
  EXPECT_LT(s.number("compare.lem_md.unmatched_md"), 0.2 * matched);
  EXPECT_GT(s.number("compare.lem_md.normal_force_correlation"), 0.8);
  EXPECT_GT(s.number("compare.lem_md.tangential_force_correlation"), 0.7);
  for (const char* f : {"contacts_lem.vtp", "contacts_md.vtp"}) EXPECT_TRUE(fs::exists(out / f));
  // The report plots the comparison from the compare stage's /compare group.
  const auto report = run("report " + out.string());
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_TRUE(fs::exists(out / "compare_lem_md.png"));
  EXPECT_TRUE(fs::exists(out / "networks_lem_md.png"));  // the two maps side by side
  fs::remove_all(out);
}

namespace {

// The shipped composite scene with its text edited: each pair (from, to) replaced once.
fs::path composite_variant(const fs::path& dir,
                           const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text =
      forcechain::test::read_text(fs::path(SHIPPED_SCENES) / "verify/lem-vs-fem-composite.prm");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const fs::path scene = dir / "scene.prm";
  std::ofstream(scene) << text;
  return scene;
}

}  // namespace

// The heterogeneous composite (scenes/verify/lem-vs-fem-composite.prm): the continuum of the
// packing's particles and bridges on a CGAL triangle mesh. At k^p/k^m = 1 the two methods
// model one porous elastic body (facet springs with α = 1 are elastically uniform), which has
// no closed form: they differ by the lattice's resolution of the pores. The box's lattice cut
// at them ends at a staircase of whole cells whose outer bonds are gone (a strip of W = 15
// bonds carries 3.6 % less than E ε W: tests/mesh/test_solid_domain.cpp), 5.7 % softer here at
// 8 nodes per d_min; the lattice conforming to the pores (the default) is the softer by the
// curvature of their outlines and the corners where its images are left out only, 4.3 %
// (5 % allowed, and at most 0.85 of the cut lattice's).
TEST(FemComposite, HomogeneousPorousBodyAgrees) {
  const fs::path out = fresh_dir("composite-contrast-1");
  const std::pair<std::string, std::string> one_modulus = {"set Particle Young's modulus = 1e10",
                                                           "set Particle Young's modulus = 1e9"};
  const auto scene = composite_variant(out / "scene", {one_modulus});
  const auto r = run("run " + scene.string() + " --output " + (out / "run").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out / "run");
  EXPECT_EQ(s.text("lattice.pore_boundaries"), "conforming");
  const double conforming = s.number("fem.mean_stress_vs_lattice");
  EXPECT_LT(conforming, 0.05);
  EXPECT_LT(s.number("fem.stress_yy_distribution.all.mean_lem") /
                s.number("fem.stress_yy_distribution.all.mean_fem"),
            1);  // the free surfaces make the lattice the softer
  EXPECT_LT(s.number("fem.l2_error_vs_lattice.displacement"), 0.06);
  EXPECT_LT(s.number("fem.stress_yy_distribution.all.ks_distance"), 0.07);
  EXPECT_LT(s.number("fem.stress_yy_distribution.particle.ks_distance"), 0.07);
  EXPECT_NEAR(s.number("fem.stress_yy_distribution.all.spread_lem"),
              s.number("fem.stress_yy_distribution.all.spread_fem"), 0.05);
  const auto cut_scene =
      composite_variant(out / "cut-scene", {one_modulus,
                                            {"set Matrix volume fraction     = 0.05",
                                             "set Matrix volume fraction     = 0.05\n"
                                             "  set Pore boundaries = cut"}});
  const auto rc =
      run("run " + cut_scene.string() + " --output " + (out / "cut").string() + " --quiet");
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  const double cut = summary(out / "cut").number("fem.mean_stress_vs_lattice");
  EXPECT_LT(conforming, 0.85 * cut) << "cut " << cut;
  fs::remove_all(out);
}

// At k^p/k^m = 10 with interface bonds in series on the lattice conforming to the pores (the
// defaults) the lattice meets the continuum of its own geometry: the mean σ_yy within 5 % at 8
// nodes per d_min (issue target, 3.3 % measured), and the difference falls at least at first
// order in the bond length (8 → 12 nodes per d_min: at most (8/12)·1.1 of the coarse one; 0.40
// measured). With the interface as a phase of its own (E^m over every interface bond, half of
// which lies in a particle: a soft skin round each particle) it is several times larger.
TEST(FemComposite, SeriesBondsMeetTheContinuumOfTheirGeometry) {
  const fs::path out = fresh_dir("composite");
  const auto r = run("run " + std::string(SHIPPED_SCENES) +
                     "/verify/lem-vs-fem-composite.prm --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  EXPECT_EQ(s.text("lem.interface_bonds"), "series");
  // The mesh: the disks' area in equal-area polygons, the bridges' matrix that of the exact
  // geometry the lattice conforms to (to 1 %: the disks' polygons move the bridges' ends by
  // 1e-3 of their length), every lattice node compared.
  EXPECT_LT(std::abs(s.number("fem.composite.particle_volume_error")), 1e-4);
  EXPECT_NEAR(s.number("fem.composite.matrix_volume_fraction") /
                  s.number("lattice.exact_matrix_volume_fraction"),
              1, 0.01);
  EXPECT_EQ(s.number("fem.stress_yy_distribution.all.nodes"), s.number("lattice.nodes"));
  EXPECT_LT(s.number("fem.relative_residual"), 1e-9);
  const double coarse = s.number("fem.mean_stress_vs_lattice");
  EXPECT_LT(coarse, 0.05);
  // ParaView: the continuum's material ids beside the lattice's cells.
  EXPECT_NE(forcechain::test::read_text(out / "fem.vtu").find("Name=\"material_id\""),
            std::string::npos);
  const auto report = run("report " + out.string());
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_TRUE(fs::exists(out / "fem_node_stress_pdf.png"));

  const fs::path finer = fresh_dir("composite-12");
  const std::pair<std::string, std::string> fixed_mesh = {
      "set Domain          = composite",
      "set Domain          = composite\n  set Cell size       = 1.2e-4"};
  const auto scene = composite_variant(
      finer / "scene",
      {{"Nodes per minimum diameter = 8", "Nodes per minimum diameter = 12"}, fixed_mesh});
  const auto r12 =
      run("run " + scene.string() + " --output " + (finer / "run").string() + " --quiet");
  ASSERT_EQ(r12.exit_code, 0) << r12.err;
  const double fine = summary(finer / "run").number("fem.mean_stress_vs_lattice");
  EXPECT_LT(fine, 1.1 * (8.0 / 12.0) * coarse)
      << "8 nodes per d_min: " << coarse << ", 12: " << fine;

  const fs::path phase = fresh_dir("composite-phase");
  const auto phase_scene = composite_variant(
      phase / "scene", {{"set Shear ratio              = 1",
                         "set Shear ratio              = 1\n  set Interface bonds = phase"},
                        fixed_mesh});
  const auto rp =
      run("run " + phase_scene.string() + " --output " + (phase / "run").string() + " --quiet");
  ASSERT_EQ(rp.exit_code, 0) << rp.err;
  EXPECT_GT(summary(phase / "run").number("fem.mean_stress_vs_lattice"), 5 * coarse);
  fs::remove_all(out);
  fs::remove_all(finer);
  fs::remove_all(phase);
}
