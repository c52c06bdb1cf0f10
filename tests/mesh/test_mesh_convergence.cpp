// Verification: discretised bridge and particle areas converge to their closed forms under
// lattice refinement (physics.md §2: "The particle contours must be resolved").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesh/lattice_builder.h"
#include "mesh/phase_labelling.h"

using namespace forcechain;
using namespace forcechain::mesh;

namespace {

Box<2> make_box(double x0, double y0, double x1, double y1) {
  Box<2> box;
  box.min = Vec<2>(x0, y0);
  box.max = Vec<2>(x1, y1);
  return box;
}

LatticeGeometry<2> random_lattice(const Box<2>& box, double spacing, std::uint64_t seed) {
  LatticeParameters p;
  p.spacing = spacing;
  RandomStream random(seed, "lattice");
  return build_lattice(box, p, random);
}

// Two disks of radius R with gap g, centres on the x axis, symmetric about x = 0.
constexpr double R = 1, gap = 0.1, w0 = 0.3;

Packing<2> two_disks(const Box<2>& box) {
  Packing<2> packing;
  packing.box = box;
  packing.add(Vec<2>(-(R + gap / 2), 0), R);
  packing.add(Vec<2>(R + gap / 2, 0), R);
  return packing;
}

// Bridge of half-width h = w·R between the centres: the rectangle 2h × (2R + g) minus the two
// parts of the disks inside it, each the half strip {|y| ≤ h} of a disk: h√(R² − h²) + R²
// asin(h/R).
double bridge_area(double w) {
  const double h = w * R;
  return 2 * h * (2 * R + gap) - 2 * (h * std::sqrt(R * R - h * h) + R * R * std::asin(h / R));
}

}  // namespace

TEST(BridgeConvergence, MatrixAreaAndWidthConvergeToTheThinBridge) {
  // Error of a random-lattice indicator set: cells cut by the contour are taken whole or not at
  // all, unbiased on average, so the error is a sum of ~perimeter/s random terms of size ~s²:
  // expected rate ~s^1.5. Asserted: the seed-averaged error falls by more than 3× over three
  // halvings (expected ~20×), and is below 1% on the finest lattice.
  const Box<2> box = make_box(-0.5, -0.5, 0.5, 0.5);
  const Packing<2> packing = two_disks(box);
  const double exact = bridge_area(w0);
  const std::vector<double> spacings = {0.02, 0.01, 0.005, 0.0025};
  const int seeds = 4;
  std::vector<double> area_error, width_error;
  for (double s : spacings) {
    double ea = 0, ew = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto original = random_lattice(box, s, std::uint64_t(seed));
      // Fixed width w0 (pore filling up to w0): the matrix is the discretised bridge.
      auto filled = original;
      LabellingParameters fill;
      fill.fill_pores = true;
      fill.max_width_factor = w0;
      const auto report = label_phases(filled, packing, fill);
      EXPECT_EQ(report.bridges, 1u);
      ea += std::abs(report.matrix_volume_fraction * box.volume() - exact) / exact;
      // Target ρ^m of the exact bridge: the bisection must find w ≈ w0.
      auto lattice = original;
      LabellingParameters target;
      target.matrix_volume_fraction = exact / box.volume();
      target.tolerance = 1e-2;
      const auto bisected = label_phases(lattice, packing, target);
      ew += std::abs(bisected.width_factor - w0) / w0;
    }
    area_error.push_back(ea / seeds);
    width_error.push_back(ew / seeds);
    std::printf("spacing %.4f  bridge area error %.3e  width error %.3e\n", s, area_error.back(),
                width_error.back());
  }
  EXPECT_LT(area_error.back(), area_error.front() / 3);
  EXPECT_LT(width_error.back(), width_error.front() / 3);
  EXPECT_LT(area_error.back(), 1e-2);
  EXPECT_LT(width_error.back(), 1e-2);
}

TEST(ParticleVolumeConvergence, ErrorDecreasesUnderRefinement) {
  // Two unit disks inside the box: exact area 2π. Same error model as the bridge (rate ~s^1.5);
  // asserted: the seed-averaged |error| falls by more than 3× over three halvings and is below
  // 1e-3 on the finest lattice. The report's figure is checked against an independent sum.
  const Box<2> box = make_box(-2.1, -1.1, 2.1, 1.1);
  const Packing<2> packing = two_disks(box);
  const std::vector<double> spacings = {0.04, 0.02, 0.01, 0.005};
  const int seeds = 2;
  std::vector<double> error;
  for (double s : spacings) {
    double e = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      auto lattice = random_lattice(box, s, std::uint64_t(seed));
      LabellingParameters p;
      const auto report = label_phases(lattice, packing, p);
      double particle_area = 0;
      for (std::size_t n = 0; n < lattice.nodes(); ++n)
        if (lattice.node_phase[n] == NodePhase::particle) particle_area += lattice.node_volume[n];
      const double independent = (particle_area - 2 * M_PI * R * R) / (2 * M_PI * R * R);
      EXPECT_NEAR(report.particle_volume_error, independent, 1e-12);
      e += std::abs(independent);
    }
    error.push_back(e / seeds);
    std::printf("spacing %.4f  particle area error %.3e\n", s, error.back());
  }
  EXPECT_LT(error.back(), error.front() / 3);
  EXPECT_LT(error.back(), 1e-3);
}
