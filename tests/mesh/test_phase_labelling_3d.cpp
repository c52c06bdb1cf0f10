// Phase labelling, cementing bridges and floating pieces in 3D (physics.md §2 "Phases and
// labelling", "Cementing matrix"), on simple cubic lattices (cubic_lattice.h) whose node
// volumes are known exactly, against closed forms and brute-force references.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "core/packing_generation.h"
#include "mesh/phase_labelling.h"
#include "tests/mesh/cubic_lattice.h"
#include "tests/mesh/lattice_test_util.h"
#include "tests/mesh/mesh_test_util.h"

using namespace forcechain;
using namespace forcechain::mesh;
using namespace forcechain::mesh::test_util;

namespace {

using mesh::testing::make_box;

double ball(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// The particle of x by brute force: the smallest power distance among the balls holding x.
int particle_at(const Vec<3>& x, const Packing<3>& packing) {
  int best = -1;
  double best_power = 0;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const double power =
        (x - packing.center[i]).squaredNorm() - packing.radius[i] * packing.radius[i];
    if (power < 0 && (best < 0 || power < best_power)) {
      best = int(i);
      best_power = power;
    }
  }
  return best;
}

// Distance from x to the nearest of the spheres' surfaces: the test's geometry keeps every node
// clear of them by a margin, so that "|x − c| < r" has one answer whatever the rounding.
double distance_to_spheres(const Vec<3>& x, const Packing<3>& packing) {
  double d = INFINITY;
  for (std::size_t i = 0; i < packing.size(); ++i)
    d = std::min(d, std::abs((x - packing.center[i]).norm() - packing.radius[i]));
  return d;
}

// Rigorous bound on |Σ_{x_n ∈ R} V_n − |R ∩ box||: the cells (cubes of side h about the nodes,
// clipped to the box) partition the box, and a cell wholly inside or outside R contributes
// exactly; the others lie within √3h/2 of ∂R, and each contributes at most its volume.
// `distance` is the distance from a point to ∂R (or a lower bound of it).
double cut_cell_bound(const LatticeGeometry<3>& lattice, double h,
                      const std::function<double(const Vec<3>&)>& distance) {
  double bound = 0;
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    if (distance(lattice.node_position[n]) <= std::sqrt(3.0) / 2 * h)
      bound += lattice.node_volume[n];
  return bound;
}

double phase_volume(const LatticeGeometry<3>& lattice, NodePhase phase) {
  double v = 0;
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    if (lattice.node_phase[n] == phase) v += lattice.node_volume[n];
  return v;
}

// The bridge between two spheres of radii r_i at c_i and r_j at c_j = c_i + L·e: the cylinder
// of radius ρ = w·min(r_i, r_j) about the axis over 0 ≤ s ≤ L, less both balls.
struct TwoSphereBridge {
  Vec<3> ci, axis;
  double ri, rj, length;

  Vec<3> cj() const { return ci + length * axis; }
  Packing<3> packing(const Box<3>& box, const Vec<3>& shift = Vec<3>::Zero()) const {
    Packing<3> p;
    p.box = box;
    p.add(ci + shift, ri);
    p.add(cj() + shift, rj);
    return p;
  }
  // Its volume, for r_i + r_j ≤ L (the balls' parts in the cylinder are then disjoint): the
  // cylinder πρ²L less, for each ball, its part in the cylinder. For ball i (centre at s = 0)
  // that part is the full disk πρ² for 0 ≤ s ≤ t = √(r² − ρ²) and the ball's own section
  // π(r² − s²) for t ≤ s ≤ r:  πρ²t + π(2r³/3 − r²t + t³/3); likewise for ball j from s = L.
  double volume(double w) const {
    const double rho = w * std::min(ri, rj);
    auto inside = [&](double r) {
      const double t = std::sqrt(r * r - rho * rho);
      return M_PI * rho * rho * t + M_PI * (2 * r * r * r / 3 - r * r * t + t * t * t / 3);
    };
    return M_PI * rho * rho * length - inside(ri) - inside(rj);
  }
  // Distance from x to the bridge's boundary at w: the band of the cylinder's side outside both
  // balls (t_i ≤ s ≤ L − t_j) and the spherical caps of the balls inside the cylinder (their
  // rims are the band's end circles; the end disks lie inside the balls and bound nothing).
  double distance_to_boundary(const Vec<3>& x, double w, const Vec<3>& shift) const {
    const double rho = w * std::min(ri, rj);
    const Vec<3> d = x - ci - shift;
    const double s = d.dot(axis), radial = (d - s * axis).norm();
    const double ti = std::sqrt(ri * ri - rho * rho), tj = std::sqrt(rj * rj - rho * rho);
    auto to_rim = [&](double s_rim) { return std::hypot(radial - rho, s - s_rim); };
    const double band = std::hypot(radial - rho, std::max({0.0, ti - s, s - (length - tj)}));
    // A point in the cap's cone is nearest to the sphere; one outside it, to the cap's rim.
    const double cap_i = s * ri >= ti * d.norm() ? std::abs(d.norm() - ri) : to_rim(ti);
    const Vec<3> dj = x - cj() - shift;
    const double sj = -dj.dot(axis);
    const double cap_j = sj * rj >= tj * dj.norm() ? std::abs(dj.norm() - rj) : to_rim(length - tj);
    return std::min({band, cap_i, cap_j});
  }
  bool contains(const Vec<3>& x, double w, const Vec<3>& shift) const {
    const Vec<3> d = x - ci - shift;
    const double s = d.dot(axis);
    const double radial2 = d.squaredNorm() - s * s;
    const double rho = w * std::min(ri, rj);
    return s >= 0 && s <= length && radial2 <= rho * rho && d.norm() >= ri &&
           (x - cj() - shift).norm() >= rj;
  }
};

// The pair of the bridge tests: radii 0.2 and 0.15 (w applies to the smaller), gap 0.05, an
// axis along no lattice direction, inside a box of whole cells of 0.0125 with room around.
TwoSphereBridge oblique_bridge() {
  TwoSphereBridge b;
  b.ci = Vec<3>(0.2203, 0.2411, 0.2497);
  b.axis = Vec<3>(1, 0.3, 0.2).normalized();
  b.ri = 0.2;
  b.rj = 0.15;
  b.length = 0.4;
  return b;
}
const Box<3> bridge_box = make_box<3>(Vec<3>::Zero(), Vec<3>(0.8, 0.55, 0.5));
constexpr double bridge_spacing = 0.0125;

}  // namespace

TEST(BallBoxIntersection, MatchesClosedForms) {
  // The quadrature is asked for 1e-14 of the ball; 1e-12 leaves room for the rounding of a
  // few hundred slice areas.
  const Box<3> box = make_box<3>(Vec<3>::Zero(), Vec<3>(2, 1, 1.5));
  const double r = 0.3, v = ball(r), tol = 1e-12 * v;
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(1, 0.5, 0.7), r, box), v, tol);
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(1, 0.5, 0), r, box), v / 2, tol);     // face
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(2, 0.5, 0), r, box), v / 4, tol);     // edge
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(2, 1, 1.5), r, box), v / 8, tol);     // corner
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(0.5, 0, 0.75), r, box), v / 2, tol);  // y face
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(5, 5, 5), r, box), 0, tol);
  EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(2.25, 0.5, 0.7), r, box),
              M_PI * 0.05 * 0.05 * (3 * r - 0.05) / 3, tol);  // a cap beyond the x face
  // A cap of height h cut off by one face, the centre outside (the cap is in) or inside (the
  // cap is out): πh²(3r − h)/3.
  for (double h : {0.02, 0.1, 0.25}) {
    const double cap = M_PI * h * h * (3 * r - h) / 3;
    EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(1, 0.5, 1.5 + r - h), r, box), cap, tol) << h;
    EXPECT_NEAR(ball_box_intersection_volume(Vec<3>(1, 0.5, 1.5 - r + h), r, box), v - cap, tol)
        << h;
  }
  // A slab |z| ≤ a through the centre: ∫_{−a}^{a} π(r² − z²) dz = π(2ar² − 2a³/3).
  const double a = 0.13;
  EXPECT_NEAR(
      ball_box_intersection_volume(Vec<3>(1, 0.5, 0.7), r,
                                   make_box<3>(Vec<3>(0, 0, 0.7 - a), Vec<3>(2, 1, 0.7 + a))),
      M_PI * (2 * a * r * r - 2 * a * a * a / 3), tol);
  // Eight boxes meeting at a point inside the ball partition it: each piece is cut by three
  // faces at offsets of no symmetry (corners and edges of the box inside the ball).
  const Vec<3> c(0.5, 0.5, 0.5), split(0.62, 0.41, 0.47);
  const double R = 0.4;
  double pieces = 0;
  for (int k = 0; k < 8; ++k) {
    Box<3> piece;
    for (int d = 0; d < 3; ++d) {
      const bool upper = (k >> d) & 1;
      piece.min[d] = upper ? split[d] : 0;
      piece.max[d] = upper ? 1 : split[d];
    }
    pieces += ball_box_intersection_volume(c, R, piece);
  }
  EXPECT_NEAR(pieces, ball(R), 1e-12 * ball(R));
}

TEST(SegmentLengthInBall, MatchesChords) {
  const Vec<3> c(1, 2, 3);
  const double r = 0.5;
  const Vec<3> e = Vec<3>(1, -2, 0.5).normalized();
  const Vec<3> n = e.cross(Vec<3>(0, 0, 1)).normalized();  // normal to e
  EXPECT_NEAR(segment_length_in_ball<3>(c - e, c + e, c, r), 2 * r, 1e-15);
  EXPECT_NEAR(segment_length_in_ball<3>(c, c + e, c, r), r, 1e-15);
  EXPECT_NEAR(segment_length_in_ball<3>(c + 0.3 * n - e, c + 0.3 * n + e, c, r),
              2 * std::sqrt(r * r - 0.09), 1e-15);
  EXPECT_NEAR(segment_length_in_ball<3>(c + 0.2 * e, c + 0.3 * e, c, r), 0.1, 1e-15);
  EXPECT_EQ(segment_length_in_ball<3>(c + 0.6 * n - e, c + 0.6 * n + e, c, r), 0);
  EXPECT_EQ(segment_length_in_ball<3>(c + 0.6 * e, c + e, c, r), 0);
}

TEST(PhaseLabelling3d, SphereHoldsExactlyTheNodesWithinItsRadius) {
  // One sphere, ρ^m = 0: the nodes left are those with |x − c| < r, all of particle 0, and the
  // particle's volume Σ V is 4/3πr³ to within the cut cells' volume (cut_cell_bound, ∝ h).
  // Over uniform offsets of the grid, Σ V is an unbiased estimate of the ball's volume (∫ over
  // the offsets of Σ_n 1(u + x_n ∈ B) h³ du = |B|), so the mean error over 16 random offsets is
  // within 4 standard errors of zero: a systematic error (a radius off by a fraction of h)
  // would show there. The error's spread over the offsets falls as (h/r)² (the variance of a
  // ball's lattice-point count over translations grows as its surface, (r/h)²): it must fall
  // by more than 2 when h halves (4 in theory; the rms of 16 values scatters by ~20 %).
  const Box<3> box = make_box<3>(Vec<3>::Zero(), Vec<3>::Ones());
  const double r = 0.3;
  const Vec<3> c0(0.5037, 0.4921, 0.5113);
  std::vector<double> rms;
  for (int cells : {20, 40}) {
    const double h = 1.0 / cells;
    const auto original = cubic_lattice(box, h);
    RandomStream random(std::uint64_t(cells), "offsets");
    std::vector<double> errors;
    for (int offset = 0; offset <= 16; ++offset) {
      const Vec<3> c = c0 + (offset == 0 ? Vec<3>::Zero()
                                         : Vec<3>(h * random.uniform(), h * random.uniform(),
                                                  h * random.uniform()));
      Packing<3> packing;
      packing.box = box;
      packing.add(c, r);
      std::size_t inside = 0;
      double margin = INFINITY;
      for (const Vec<3>& x : original.node_position) {
        inside += (x - c).norm() < r;
        margin = std::min(margin, distance_to_spheres(x, packing));
      }
      ASSERT_GT(margin, 1e-9);
      auto lattice = original;
      const auto report = label_phases(lattice, packing, LabellingParameters{});
      EXPECT_EQ(report.particle_nodes, inside);
      EXPECT_EQ(lattice.nodes(), inside);
      EXPECT_EQ(report.removed_nodes, original.nodes() - inside);
      EXPECT_EQ(report.matrix_nodes, 0u);
      for (std::size_t n = 0; n < lattice.nodes(); ++n) {
        ASSERT_EQ(lattice.node_particle[n], 0);
        ASSERT_LT((lattice.node_position[n] - c).norm(), r);
      }
      expect_consistent_bonds(lattice);
      // The report's error is against the exact volume, the ball's whole one here.
      const double volume = phase_volume(lattice, NodePhase::particle);
      EXPECT_NEAR(report.particle_volume_error, volume / ball(r) - 1, 1e-12);
      if (offset > 0) {
        errors.push_back(volume / ball(r) - 1);
        continue;
      }
      const double bound = cut_cell_bound(
          original, h, [&](const Vec<3>& x) { return std::abs((x - c).norm() - r); });
      EXPECT_LE(std::abs(volume - ball(r)), bound) << "h = " << h;
      std::cout << "h = 1/" << cells << ": particle volume error " << volume / ball(r) - 1
                << ", cut-cell bound " << bound / ball(r) << "\n";
    }
    const auto s = statistics(errors);
    double square = 0;
    for (double e : errors) square += e * e;
    rms.push_back(std::sqrt(square / double(errors.size())));
    std::cout << "  over " << errors.size() << " offsets: mean " << s.mean << " ± "
              << s.standard_error << ", rms " << rms.back() << "\n";
    EXPECT_LT(std::abs(s.mean), 4 * s.standard_error) << "h = " << h;
  }
  EXPECT_LT(rms[1], 0.5 * rms[0]);
}

TEST(PhaseLabelling3d, SphereOnAFaceIsHalvedByTheBox) {
  // Centred on the face z = 0, whose nodes hold half cells: the exact reference is half the
  // ball (ball_box_intersection_volume), and Σ V is within the cut cells' volume of it.
  const Box<3> box = make_box<3>(Vec<3>::Zero(), Vec<3>::Ones());
  const double h = 1.0 / 40, r = 0.3;
  const Vec<3> c(0.5037, 0.4921, 0);
  Packing<3> packing;
  packing.box = box;
  packing.add(c, r);
  auto lattice = cubic_lattice(box, h);
  const double bound =
      cut_cell_bound(lattice, h, [&](const Vec<3>& x) { return std::abs((x - c).norm() - r); });
  const auto report = label_phases(lattice, packing, LabellingParameters{});
  const double volume = phase_volume(lattice, NodePhase::particle);
  EXPECT_NEAR(report.particle_volume_error, volume / (ball(r) / 2) - 1, 1e-12);
  EXPECT_LE(std::abs(volume - ball(r) / 2), bound);
  std::cout << "half ball: error " << report.particle_volume_error << ", bound "
            << bound / (ball(r) / 2) << "\n";
}

TEST(PhaseLabelling3d, TouchingAndOverlappingSpheresHaveContactBondsAlongTheirChords) {
  // Two spheres touching (gap 0) or overlapping by 0.02, along an oblique axis, ρ^m = 0. The
  // contact bonds are exactly the bonds between a node of each (brute force by power
  // distance); each bond's length inside its end nodes' spheres is the chord of that sphere
  // on the bond's line clipped to the bond, here along a lattice axis d: the sphere spans
  // c_d ± √(r² − ρ²) at the bond's distance ρ from the line through c along d. Tolerance: the
  // rounding of the chord's root, 1e-12 of h.
  const Box<3> box = make_box<3>(Vec<3>::Zero(), Vec<3>(1, 0.6, 0.6));
  const double h = 0.02, r1 = 0.25, r2 = 0.23;
  const Vec<3> c1(0.2607, 0.3013, 0.2989), e = Vec<3>(1, 0.1, -0.05).normalized();
  for (double overlap : {0.0, 0.02}) {
    Packing<3> packing;
    packing.box = box;
    packing.add(c1, r1);
    packing.add(c1 + (r1 + r2 - overlap) * e, r2);
    const auto original = cubic_lattice(box, h);
    double margin = INFINITY;
    for (const Vec<3>& x : original.node_position)
      margin = std::min(margin, distance_to_spheres(x, packing));
    ASSERT_GT(margin, 1e-9);
    std::size_t contacts = 0;
    for (const auto& [a, b] : original.bond_nodes) {
      const int ia = particle_at(original.node_position[std::size_t(a)], packing);
      const int ib = particle_at(original.node_position[std::size_t(b)], packing);
      contacts += ia >= 0 && ib >= 0 && ia != ib;
    }
    ASSERT_GT(contacts, 10u) << "overlap " << overlap;

    auto lattice = original;
    const auto report = label_phases(lattice, packing, LabellingParameters{});
    EXPECT_EQ(report.contact_bonds, contacts) << "overlap " << overlap;
    EXPECT_EQ(report.matrix_nodes, 0u);
    expect_consistent_bonds(lattice);
    std::size_t flagged = 0, longer_than_bond = 0;
    for (std::size_t k = 0; k < lattice.bonds(); ++k) {
      const auto [a, b] = lattice.bond_nodes[k];
      const Vec<3>&xa = lattice.node_position[std::size_t(a)],
            &xb = lattice.node_position[std::size_t(b)];
      const int ia = particle_at(xa, packing), ib = particle_at(xb, packing);
      EXPECT_EQ(lattice.node_particle[std::size_t(a)], ia);
      EXPECT_EQ(lattice.node_particle[std::size_t(b)], ib);
      EXPECT_EQ(lattice.bond_is_contact[k], ia != ib);
      flagged += lattice.bond_is_contact[k];
      int d = 0;
      (xb - xa).cwiseAbs().maxCoeff(&d);
      const int ends[2] = {ia, ib};
      double sum = 0;
      for (int end = 0; end < 2; ++end) {
        const Vec<3>& c = packing.center[std::size_t(ends[end])];
        const double rr = packing.radius[std::size_t(ends[end])];
        const double off_axis2 = (xa - c).squaredNorm() - (xa[d] - c[d]) * (xa[d] - c[d]);
        const double half = std::sqrt(rr * rr - off_axis2);
        const double chord = std::max(0.0, std::min(std::max(xa[d], xb[d]), c[d] + half) -
                                               std::max(std::min(xa[d], xb[d]), c[d] - half));
        EXPECT_NEAR(lattice.bond_particle_length[k][std::size_t(end)], chord, 1e-12 * h);
        if (ia == ib) {
          EXPECT_NEAR(chord, h, 1e-12 * h);
        }
        sum += chord;
      }
      // Touching, the chords of a contact bond leave a gap between the spheres; overlapping,
      // the bonds through the lens have chords that add up to more than the bond.
      longer_than_bond += ia != ib && sum > h * (1 + 1e-12);
    }
    EXPECT_EQ(flagged, contacts);
    if (overlap == 0) {
      EXPECT_EQ(longer_than_bond, 0u);
    } else {
      EXPECT_GT(longer_than_bond, 0u);
    }
    std::cout << "overlap " << overlap << ": " << contacts << " contact bonds, " << longer_than_bond
              << " through the lens\n";
  }
}

TEST(PhaseLabelling3d, BridgeHoldsExactlyTheNodesOfTheCylinderOutsideBothBalls) {
  // Width factor given (w = 0.6, and 0.95, where the cylinder leaves the smaller ball's side
  // within the bridge's bounding box, so that its ends count): the matrix nodes are exactly
  // those inside the cylinder of radius w·min(r_i, r_j) about the centres' segment and outside
  // both balls (brute force), and Σ V over them is the closed form (TwoSphereBridge::volume)
  // to within the cut cells' volume, a loose bound here: the bridge is only 7 cells across.
  // Over uniform offsets of the grid Σ V is an unbiased estimate of the bridge's volume, so
  // the mean over 12 random offsets at w = 0.6 is within 4 standard errors of the closed form,
  // and that standard error is under 2 % of it: a bridge a cell wider or a cap of a ball
  // counted in would be several times outside.
  const TwoSphereBridge bridge = oblique_bridge();
  const double h = bridge_spacing;
  const auto original = cubic_lattice(bridge_box, h);
  RandomStream random(5, "offsets");
  std::vector<double> volumes;
  for (int run = 0; run < 14; ++run) {
    const double w = run == 1 ? 0.95 : 0.6;
    const double exact = bridge.volume(w);
    const Vec<3> shift =
        run < 2 ? Vec<3>::Zero()
                : Vec<3>(h * random.uniform(), h * random.uniform(), h * random.uniform());
    const Packing<3> packing = bridge.packing(bridge_box, shift);
    LabellingParameters p;
    p.bridge_max_gap_ratio = 0.2;  // the gap 0.05 is below 0.2·d_j = 0.06
    p.given_width_factor = w;
    auto lattice = original;
    const auto report = label_phases(lattice, packing, p);
    ASSERT_EQ(lattice.bridge_pairs.size(), 1u);
    EXPECT_EQ(lattice.bridge_pairs[0], (std::array<int, 2>{0, 1}));
    EXPECT_EQ(report.width_factor, w);
    const double volume = phase_volume(lattice, NodePhase::matrix);
    EXPECT_NEAR(report.matrix_volume_fraction, volume / bridge_box.volume(), 1e-15);
    if (run >= 2) {
      volumes.push_back(volume);
      continue;
    }
    std::size_t inside = 0;
    double margin = INFINITY;
    for (const Vec<3>& x : original.node_position) {
      inside += bridge.contains(x, w, shift);
      margin = std::min(margin, bridge.distance_to_boundary(x, w, shift));
    }
    ASSERT_GT(margin, 1e-9);
    EXPECT_EQ(report.matrix_nodes, inside) << "w = " << w;
    for (std::size_t n = 0; n < lattice.nodes(); ++n)
      if (lattice.node_phase[n] == NodePhase::matrix) {
        ASSERT_TRUE(bridge.contains(lattice.node_position[n], w, shift));
        ASSERT_EQ(lattice.node_bridge[n], 0);
      }
    expect_consistent_bonds(lattice);
    const double bound = cut_cell_bound(
        original, h, [&](const Vec<3>& x) { return bridge.distance_to_boundary(x, w, shift); });
    EXPECT_LE(std::abs(volume - exact), bound) << "w = " << w;
    std::cout << "bridge at w = " << w << ": " << inside << " nodes, volume " << volume
              << " against " << exact << " (cut-cell bound " << bound << ")\n";
  }
  const double exact = bridge.volume(0.6);
  const auto s = statistics(volumes);
  std::cout << "  over " << volumes.size() << " offsets: " << s.mean << " ± " << s.standard_error
            << " against " << exact << "\n";
  EXPECT_LT(std::abs(s.mean - exact), 4 * s.standard_error);
  EXPECT_LT(s.standard_error, 0.02 * exact);
}

TEST(PhaseLabelling3d, WidthSearchReachesTheTargetMatrixFraction) {
  // The bridge of the test above with ρ^m as the target: the closed form's volume at w = 0.6
  // over the box. A node holds 1e-3 of the bridge, so the closest step of ρ^m(w) is within
  // 5e-4 of the target: tolerance 2e-3. The w found gives a closed-form volume within 5 % of
  // the target (the lattice's own volume scatters by about 1 % about the closed form, and
  // dV/dw ≈ 2V/w).
  const TwoSphereBridge bridge = oblique_bridge();
  const double target = bridge.volume(0.6) / bridge_box.volume();
  auto lattice = cubic_lattice(bridge_box, bridge_spacing);
  LabellingParameters p;
  p.bridge_max_gap_ratio = 0.2;
  p.matrix_volume_fraction = target;
  p.tolerance = 2e-3;
  const auto report = label_phases(lattice, bridge.packing(bridge_box), p);
  EXPECT_NEAR(report.matrix_volume_fraction / target, 1, p.tolerance);
  EXPECT_NEAR(bridge.volume(report.width_factor) / bridge_box.volume() / target, 1, 0.05);
  EXPECT_EQ(report.bridges, 1u);
  expect_consistent_bonds(lattice);
}

namespace {

// A loose random packing of about 60 spheres (d in [0.16, 0.24], ρ^p ≈ 0.3) in the unit box.
Packing<3> random_packing(std::uint64_t seed) {
  RandomSequentialAdditionParameters p;
  p.sizes.d_min = 0.16;
  p.sizes.d_max = 0.24;
  p.target_solid_fraction = 0.3;
  RandomStream random(seed, "labelling 3d test");
  return random_sequential_addition<3>(make_box<3>(Vec<3>::Zero(), Vec<3>::Ones()), p, random,
                                       Reporter(true));
}

}  // namespace

TEST(PhaseLabelling3d, MatrixIsTheBridgesAtTheWidthFoundAndCannotExceedThePores) {
  // A random packing, pairs with gap below 0.5·min(d): the matrix is exactly the set of free
  // nodes within w·min(r_i, r_j) of an eligible pair's segment (brute force over the pairs);
  // pore filling places exactly pore_fraction_available; a target above it is an InputError
  // that names the entry and the fraction available.
  const Packing<3> packing = random_packing(3);
  ASSERT_GT(packing.size(), 40u);
  const auto original = cubic_lattice(packing.box, 1.0 / 50);
  const double ratio = 0.5;
  const auto pairs = bridge_candidate_pairs(packing, ratio);
  ASSERT_GT(pairs.size(), 20u);

  LabellingParameters fill;
  fill.fill_pores = true;
  fill.bridge_max_gap_ratio = ratio;
  auto filled = original;
  const auto full = label_phases(filled, packing, fill);
  ASSERT_GT(full.pore_fraction_available, 0.03);
  EXPECT_NEAR(full.matrix_volume_fraction, full.pore_fraction_available, 1e-12);
  EXPECT_LE(full.width_factor, fill.max_width_factor);

  // A node holds 8e-6 of the box against targets of 1e-2: the closest step is within 4e-4 of
  // them, the tolerance 1e-3.
  for (double target : {0.01, 0.02}) {
    auto lattice = original;
    LabellingParameters p;
    p.matrix_volume_fraction = target;
    p.bridge_max_gap_ratio = ratio;
    const auto report = label_phases(lattice, packing, p);
    EXPECT_NEAR(report.matrix_volume_fraction / target, 1, p.tolerance) << target;
    EXPECT_GT(report.bridges, 5u);
    expect_consistent_bonds(lattice);
    // The node that sets w lies on the threshold: allow for the rounding of distance/r_min.
    const double w = report.width_factor;
    double brute = 0;
    for (std::size_t n = 0; n < original.nodes(); ++n) {
      const Vec<3>& x = original.node_position[n];
      if (particle_at(x, packing) >= 0) continue;
      for (const auto& [i, j] : pairs) {
        const Vec<3>&ci = packing.center[std::size_t(i)], &cj = packing.center[std::size_t(j)];
        const double s = (x - ci).dot((cj - ci).normalized());
        const double radial = std::sqrt(std::max(0.0, (x - ci).squaredNorm() - s * s));
        const double r_min =
            std::min(packing.radius[std::size_t(i)], packing.radius[std::size_t(j)]);
        if (s >= 0 && s <= (cj - ci).norm() && radial <= w * (1 + 1e-12) * r_min) {
          brute += original.node_volume[n];
          break;
        }
      }
    }
    // Equal but for matrix nodes removed for want of a bond (none expected) and rounding.
    EXPECT_NEAR(brute / packing.box.volume(), report.matrix_volume_fraction, 1e-12) << target;
  }

  LabellingParameters too_much;
  too_much.bridge_max_gap_ratio = ratio;
  too_much.matrix_volume_fraction = full.pore_fraction_available * 1.05;
  auto lattice = original;
  try {
    label_phases(lattice, packing, too_much);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    std::ostringstream available;
    available << full.pore_fraction_available;
    const std::string what = e.what();
    EXPECT_NE(what.find("\"Matrix volume fraction\""), std::string::npos) << what;
    EXPECT_NE(what.find("exceeds the pore fraction " + available.str()), std::string::npos) << what;
  }
}

TEST(Connectivity3d, SphereWithoutABridgeToTheBottomFloatsAndIsRemoved) {
  // Spheres 0 (crossing the bottom face y = 0) and 1 are bridged (gap 0.02 < 0.1·d); sphere 2
  // is 0.08 from sphere 1 and farther from 0: its nodes form the only cluster without a bottom
  // node.
  auto lattice = cubic_lattice(make_box<3>(Vec<3>::Zero(), Vec<3>(1, 1.2, 1)), 0.025);
  Packing<3> packing;
  packing.box = lattice.box;
  packing.add(Vec<3>(0.3013, 0.15, 0.5021), 0.2);
  packing.add(Vec<3>(0.3013, 0.57, 0.5021), 0.2);
  packing.add(Vec<3>(0.7213, 0.8, 0.4987), 0.2);
  LabellingParameters p;
  p.given_width_factor = 0.5;
  label_phases(lattice, packing, p);
  ASSERT_EQ(lattice.bridge_pairs.size(), 1u);
  EXPECT_EQ(lattice.bridge_pairs[0], (std::array<int, 2>{0, 1}));

  std::size_t nodes_of_2 = 0;
  for (int i : lattice.node_particle) nodes_of_2 += i == 2;
  ASSERT_GT(nodes_of_2, 100u);
  const auto report = find_floating_pieces(lattice, {"bottom"});
  EXPECT_EQ(report.clusters, 2u);
  EXPECT_EQ(report.floating_clusters, 1u);
  EXPECT_EQ(report.floating_nodes, nodes_of_2);
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    EXPECT_EQ(report.node_is_floating[n], lattice.node_particle[n] == 2);

  const std::size_t before = lattice.nodes(), bonds_before = lattice.bonds();
  const auto removed = remove_floating_pieces(lattice, report);
  EXPECT_EQ(removed.removed_nodes, nodes_of_2);
  EXPECT_EQ(lattice.nodes(), before - nodes_of_2);
  EXPECT_EQ(lattice.bonds() + removed.removed_bonds, bonds_before);
  EXPECT_EQ(lattice.bond_facet_second_moment.size(), lattice.bonds());
  EXPECT_EQ(std::count(lattice.node_particle.begin(), lattice.node_particle.end(), 2), 0);
  const auto after = find_floating_pieces(lattice, {"bottom"});
  EXPECT_EQ(after.clusters, 1u);
  EXPECT_EQ(after.floating_nodes, 0u);
  expect_consistent_bonds(lattice);
  for (int n : lattice.boundary_nodes.at("bottom"))
    EXPECT_EQ(lattice.node_position[std::size_t(n)][1], 0.0);
  for (int n : lattice.boundary_nodes.at("front"))
    EXPECT_EQ(lattice.node_position[std::size_t(n)][2], 0.0);
}

TEST(BridgeCandidatePairs3d, AreThePowerDiagramNeighboursWithASmallGap) {
  // Brute-force regular triangulation: a tetrahedron of four centres is one of its cells iff
  // no other weighted point (weight r²) is closer in power than orthogonal to the four's
  // orthosphere (centre z with equal power |z − c|² − r² = R² to all four). Its edges with gap
  // below min(d) must be bridge_candidate_pairs exactly (a ratio of 1 takes in second
  // neighbours, some of them behind a third sphere). The radii are inflated by 6 % so
  // that some pairs overlap, and a last sphere is put at the centre of another, smaller (its
  // power exceeds the other's everywhere: hidden, it has no pair).
  Packing<3> packing = random_packing(8);
  packing.center.resize(30);
  packing.radius.resize(30);
  for (double& r : packing.radius) r *= 1.06;
  packing.add(packing.center[0], 0.5 * packing.radius[0]);
  const std::size_t n = packing.size();
  const double ratio = 1.0;
  std::set<std::array<int, 2>> reference;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c)
        for (std::size_t d = c + 1; d < n; ++d) {
          const std::size_t v[4] = {a, b, c, d};
          Mat<3> m;
          Vec<3> rhs;
          const Vec<3>& p0 = packing.center[a];
          const double w0 = packing.radius[a] * packing.radius[a];
          for (int k = 0; k < 3; ++k) {
            const Vec<3>& pk = packing.center[v[k + 1]];
            const double wk = packing.radius[v[k + 1]] * packing.radius[v[k + 1]];
            m.row(k) = 2 * (pk - p0).transpose();
            rhs[k] = pk.squaredNorm() - p0.squaredNorm() - wk + w0;
          }
          if (std::abs(m.determinant()) < 1e-12) continue;
          const Vec<3> z = m.fullPivLu().solve(rhs);
          const double power = (z - p0).squaredNorm() - w0;
          bool empty = true;
          for (std::size_t o = 0; o < n && empty; ++o)
            if (o != a && o != b && o != c && o != d)
              empty =
                  (z - packing.center[o]).squaredNorm() - packing.radius[o] * packing.radius[o] >
                  power;
          if (!empty) continue;
          for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) {
              const int pi = int(v[i]), pj = int(v[j]);
              const double gap = (packing.center[v[j]] - packing.center[v[i]]).norm() -
                                 packing.radius[v[i]] - packing.radius[v[j]];
              if (gap < ratio * 2 * std::min(packing.radius[v[i]], packing.radius[v[j]]))
                reference.insert({pi, pj});
            }
        }
  const auto pairs = bridge_candidate_pairs(packing, ratio);
  const std::vector<std::array<int, 2>> expected(reference.begin(), reference.end());
  EXPECT_EQ(expected, pairs);
  std::size_t overlapping = 0;
  for (const auto& [i, j] : pairs) {
    EXPECT_NE(j, int(n - 1)) << "the hidden sphere has a pair";
    overlapping += (packing.center[std::size_t(j)] - packing.center[std::size_t(i)]).norm() <
                   packing.radius[std::size_t(i)] + packing.radius[std::size_t(j)];
  }
  EXPECT_GT(overlapping, 0u);
  EXPECT_GT(pairs.size(), 30u);
  // Pairs with a small enough gap that a third sphere separates: the triangulation drops them.
  std::size_t near = 0;
  for (const auto& pair : near_pairs(packing, 2 * ratio * packing.max_radius()))
    near += pair.gap <
            ratio * 2 *
                std::min(packing.radius[std::size_t(pair.i)], packing.radius[std::size_t(pair.j)]);
  EXPECT_GT(near, pairs.size() + 5);
  std::cout << pairs.size() << " pairs (" << overlapping << " overlapping) of " << near
            << " with the gap below " << ratio << " min(d)\n";
  // Every touching or overlapping pair but the hidden sphere's is a neighbour.
  for (const auto& pair : near_pairs(packing, 0.0)) {
    if (pair.j == int(n - 1)) continue;
    EXPECT_TRUE(std::binary_search(pairs.begin(), pairs.end(), std::array<int, 2>{pair.i, pair.j}))
        << pair.i << " " << pair.j;
  }
}
