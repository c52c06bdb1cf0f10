// The seam between MD's sample and protocols and the system they drive (dem/granular_system,
// md_sample, md_protocols): a system that is not MD — a periodic cell whose pressure follows
// a linear law of its volume, p = K (1 − V/V₀), with no dynamics of its own — is a
// GranularSample's system, and MD's isotropic compaction brings it to the target pressure
// through the interface alone (the cell's velocity gradient, the servo's stiffness hook,
// friction off then on). The sample's figures against what the system reports.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dem/md_protocols.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

constexpr double kModulus = 1e4;  // K [Pa]: dp/d(−ln V) at V₀

/// A periodic unit cell of four disks whose stress is −p(V) I, p = K (1 − V/V₀): each step
/// moves the cell (CellBoundary::advance) and nothing else. Its servo stiffness sum is
/// dim·K·V per axis, so that axial_stiffness gives dim·K, the stiffness of one axis' strain
/// against the pressure when every axis moves alike (dp = K (V/V₀) Σ_d dε_d ≈ dim K dε).
class LinearCell final : public GranularSystem<2> {
 public:
  LinearCell() {
    Box<2> box;
    box.min.setZero();
    box.max.setOnes();
    box.periodic = {true, true};
    cell_ = CellBoundary<2>(box, {});
    for (int i = 0; i < 4; ++i)
      particles_.add(Vec<2>(0.25 + 0.5 * (i % 2), 0.25 + 0.5 * (i / 2)), 0.05, 7.5, 0.01);
    update_stress();
  }
  ParticleState<2>& particles() override { return particles_; }
  const ParticleState<2>& particles() const override { return particles_; }
  CellBoundary<2>& cell() override { return cell_; }
  const CellBoundary<2>& cell() const override { return cell_; }
  double time_step() const override { return 1e-3; }
  double time() const override { return steps_ * time_step(); }
  long steps() const override { return steps_; }
  void step(bool) override {
    ++steps_;
    cell_.advance(time_step(), particles_.position);
    update_stress();
  }
  const Mat<2>& stress_moment() const override { return moment_; }
  const std::vector<MdContact<2>>& contacts() const override { return none_; }
  ContactNetwork<2> contact_network() const override { return {}; }
  std::size_t bonded_contacts() const override { return 3; }
  double kinetic_energy() const override { return 0; }
  double unbalanced_force_ratio() const override { return 0; }
  void set_friction_enabled(bool enabled) override {
    friction_ = enabled;
    friction_history_.push_back(enabled);
  }
  bool friction_enabled() const override { return friction_; }
  Vec<2> servo_stiffness_sum() const override {
    return Vec<2>::Constant(2 * kModulus * cell_.box().volume());
  }
  double pressure_over_stiffness(double pressure, double) const override {
    return pressure / kModulus;
  }

  double pressure() const { return kModulus * (1 - cell_.box().volume()); }
  std::vector<bool> friction_history_;

 private:
  void update_stress() { moment_ = -pressure() * cell_.box().volume() * Mat<2>::Identity(); }

  ParticleState<2> particles_;
  CellBoundary<2> cell_;
  Mat<2> moment_ = Mat<2>::Zero();
  std::vector<MdContact<2>> none_;
  long steps_ = 0;
  bool friction_ = true;
};

}  // namespace

// The figures are the system's: σ = moment/V, z = 2 (contacts + bonds)/N = 2·3/4, p/k from
// its hook, E_k/(p V_s) = 0, and K_d = servo_stiffness_sum/V = dim·K.
TEST(GranularSample, FiguresComeFromTheSystem) {
  LinearCell cell;
  GranularSample<2> sample(cell, MdBoundary::periodic);
  Mat<2> L = Mat<2>::Zero();
  L.diagonal() = Vec<2>(-0.5, -0.5);
  cell.set_velocity_gradient(L);
  for (int k = 0; k < 10; ++k) cell.step(true);
  const MdFigures<2> f = sample.figures(100);
  const double volume = std::pow(1 - 0.5e-3, 20);  // each extent (1 + dt L_dd) per step
  EXPECT_NEAR(f.volume, volume, 1e-14);
  EXPECT_NEAR(f.pressure, kModulus * (1 - volume), 1e-9);
  EXPECT_NEAR(f.stress(0, 0), -f.pressure, 1e-9);
  EXPECT_EQ(f.stress(0, 1), 0);
  EXPECT_EQ(f.coordination, 1.5);
  EXPECT_NEAR(f.p_over_kn, f.pressure / kModulus, 1e-15);
  EXPECT_EQ(f.kinetic_energy_ratio, 0);
  EXPECT_EQ(f.steps, 10);
  const Vec<2> k = axial_stiffness(sample);
  EXPECT_NEAR(k[0], 2 * kModulus, 1e-9);
  EXPECT_NEAR(k[1], 2 * kModulus, 1e-9);
}

// MD's compaction protocol on the linear cell: the servos compress it to p within the
// protocol's tolerance (0.5 %), friction off for the frictionless phase and on after, each
// phase's end reported, the cell compressed alike on both axes and left at rest.
TEST(GranularSample, MdCompactionDrivesAnotherSystem) {
  LinearCell cell;
  GranularSample<2> sample(cell, MdBoundary::periodic);
  QuasistaticControl control;
  control.pressure_tolerance = 0.005;
  control.max_steps = 100000;
  const double target = 100;
  auto compaction =
      make_isotropic_protocol<2>("isotropic compaction", target, 0, true, 3e-2, control);
  std::vector<std::string> ended;
  const auto phase_end = [&](const GranularSample<2>&, const MdProtocol<2>&, const PhaseEnd& e) {
    ended.push_back(e.phase + (e.friction_enabled ? " with friction" : " without"));
  };
  const ProtocolOutcome outcome =
      run_protocol<2>(sample, *compaction, control, nullptr, 0, phase_end);
  ASSERT_TRUE(outcome.converged);
  EXPECT_GT(outcome.steps, 0);
  EXPECT_EQ(outcome.steps, cell.steps());
  EXPECT_NEAR(cell.pressure(), target, control.pressure_tolerance * target);
  EXPECT_NEAR(cell.box().extent()[0], cell.box().extent()[1], 1e-14);
  ASSERT_FALSE(cell.friction_history_.empty());
  EXPECT_FALSE(cell.friction_history_.front());
  EXPECT_TRUE(cell.friction_enabled());
  EXPECT_EQ(ended, (std::vector<std::string>{"frictionless without", "frictional with friction"}));
  EXPECT_TRUE(cell.velocity_gradient().isZero(0));  // left at rest
}
