// The stress-force-fabric relation on an MD triaxial test (3D, issue: within 10 %): 400
// frictional spheres compacted isotropically in a periodic cell, then compressed axially at
// constant lateral stress to 4 % axial strain (past the peak of q/p for this dense sample).
// At each 1 % of strain, the fabric of the active contacts (analysis/fabric) gives
// q/p ≈ (2/5)(a_c + a_n + a_t), against the q/p of the network's own Love–Weber stress.
// The network's stress is also checked against the MD cell stress (MdSample::stress), an
// independent sum made by the integrator, and its q/p against the triaxial protocol's
// soil-mechanics ratio (σ_1 − σ_3)/p, three times ours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/coordination.h"  // active_contacts
#include "analysis/fabric.h"
#include "core/packing_generation.h"
#include "core/random.h"
#include "dem/md_protocols.h"
#include "tests/dem/md_test_util.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

constexpr double kPressure = 8e4;   // [Pa]: κ = k_n/(p ⟨d⟩) ≈ 1e3, stiff contacts
constexpr double kStiffness = 1e5;  // [N/m]

Packing<3> loose_packing(int particles, std::uint64_t seed) {
  RandomSequentialAdditionParameters p;
  p.sizes.d_min = 1e-3;
  p.sizes.d_max = 1.5e-3;
  p.target_solid_fraction = 0.3;
  p.max_particles = particles;
  const double mean_volume = ball_volume<3>(0.5 * 1.25e-3);
  const double side = std::cbrt(particles * mean_volume / p.target_solid_fraction) * 1.05;
  Box<3> box;
  box.min.setZero();
  box.max.setConstant(side);
  box.periodic.fill(true);
  RandomStream random(seed, "fabric triaxial test");
  return random_sequential_addition<3>(box, p, random, Reporter(false));
}

struct Checkpoint {
  double strain = 0, protocol_ratio = 0;
  analysis::Fabric<3> fabric;
  double cell_stress_difference = 0;  // ‖σ_network − σ_cell‖/‖σ_cell‖
};

/// Fabric of the active contacts of the system's network (the analysis stage's default). Not
/// the backbone of analysis/coordination: a sheared frictional packing at z ≈ 4.7 has an empty
/// 4-core, so its rattler rule (fewer than dim + 1 contacts, repeated) removes every particle.
Checkpoint measure(const MdSample<3>& sample) {
  const ContactNetwork<3> network = sample.system().contact_network();
  const auto active = analysis::active_contacts(network);
  Checkpoint p;
  p.fabric = analysis::fabric<3>(network, active, sample.volume());
  // The cell stress (tension positive) over all contacts; rattlers carry next to nothing.
  const Mat<3> cell = -0.5 * (sample.stress() + sample.stress().transpose());
  const Mat<3> all = analysis::fabric<3>(network, {}, sample.volume()).stress;
  p.cell_stress_difference = (all - cell).norm() / cell.norm();
  const Vec<3> axial = sample.figures(kPressure).axial_pressure;
  p.protocol_ratio = (axial[2] - 0.5 * (axial[0] + axial[1])) / (axial.sum() / 3);
  return p;
}

}  // namespace

TEST(FabricMdTriaxial, StressForceFabricRelationHoldsWithinTenPercent) {
  const Packing<3> packing = loose_packing(400, 11);
  const MaterialTable table = dem::test_util::one_material(kStiffness, 0.3, 0.4, 2600);
  MdSystem<3> system(particles_from_packing(packing, table), packing.box, {}, table,
                     MdParameters<3>{});
  MdSample<3> sample(system, MdBoundary::periodic);
  QuasistaticControl control;
  control.inertial_number = 1e-3;
  control.pressure_tolerance = 0.005;
  control.max_steps = 400000;
  auto compaction =
      make_isotropic_protocol<3>("isotropic compaction", kPressure, 0, true, 3e-2, control);
  ASSERT_TRUE(run_protocol<3>(sample, *compaction, control, nullptr).converged);

  CriticalStateCriterion criterion;
  criterion.max_strain = 0.04;
  criterion.min_strain = 1;  // no early stop at a critical state: run to max_strain
  auto triaxial = make_triaxial_protocol<3>(kPressure, control, criterion);
  std::vector<Checkpoint> checkpoints;
  const double reference = sample.extent()[2];
  run_protocol<3>(sample, *triaxial, control, [&](const MdSample<3>& s, const MdProtocol<3>&) {
    const double strain = -std::log(s.extent()[2] / reference);
    if (strain >= 0.01 * double(checkpoints.size() + 1) - 1e-12) {
      checkpoints.push_back(measure(s));
      checkpoints.back().strain = strain;
    }
  });
  ASSERT_EQ(checkpoints.size(), 4u) << triaxial->status();
  for (const auto& p : checkpoints) {
    const auto& f = p.fabric;
    std::printf(
        "ε = %.3f: %zu contacts, a_c = %.4f, a_n = %.4f, a_t = %.4f, q/p = %.4f, "
        "(2/5)(a_c + a_n + a_t) = %.4f (relative difference %+.4f; from the tensors %.4f); "
        "protocol (σ1 − σ3)/p = %.4f; network vs cell stress %.2e\n",
        p.strain, f.contacts, f.contact.magnitude, f.normal_force.magnitude,
        f.tangential_force.magnitude, f.stress_ratio, f.stress_ratio_estimate,
        f.relative_difference, f.stress_ratio_estimate_tensor, p.protocol_ratio,
        p.cell_stress_difference);
    SCOPED_TRACE("strain " + std::to_string(p.strain));
    // The figure: the relation within 10 %.
    EXPECT_NEAR(
        f.stress_ratio_estimate,
        0.4 * (f.contact.magnitude + f.normal_force.magnitude + f.tangential_force.magnitude),
        1e-15);
    EXPECT_LT(std::abs(f.relative_difference), 0.10);
    EXPECT_LT(std::abs(f.stress_ratio_estimate_tensor / f.stress_ratio - 1), 0.10);
    // The sample is sheared: an anisotropic state whose principal axes are the loading axis
    // (fabric and forces within 25°: a sample of ~900 contacts tilts them by noise).
    EXPECT_GT(f.stress_ratio, 0.1);
    EXPECT_GT(std::abs(f.stress_deviator.direction[2]), 0.99);
    EXPECT_GT(std::abs(f.contact.direction[2]), 0.9);
    EXPECT_GT(std::abs(f.normal_force.direction[2]), 0.9);
    // Over all contacts the network's Love–Weber stress is the integrator's cell stress, to
    // round-off (two sums of the same forces, made apart).
    EXPECT_LT(p.cell_stress_difference, 1e-9);
    // Ours is (σ1 − σ3)/tr σ from the principal values; the protocol's is (σ_zz − mean
    // lateral)/p, 3× ours up to the two lateral stresses' difference, which the servos keep
    // within a few % (test_md_protocols: excursions of a small sample under 10 %, mean 1 %).
    EXPECT_NEAR(p.protocol_ratio, 3 * f.stress_ratio, 0.05 * p.protocol_ratio);
  }
}
