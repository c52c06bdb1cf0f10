// Clusters of positive and negative particle pressure on lattices with known spanning
// clusters, periodic and not (physics.md §6).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/pressure_phases.h"
#include "core/errors.h"

using namespace forcechain;
using namespace forcechain::analysis;

namespace {

// Simple square (2D) / cubic (3D) lattice of n^dim particles, spacing 1, radius 0.5, filling
// the box [0, n]^dim; nearest neighbours in contact with f_n = 1 (across the faces of
// periodic axes too, branch of the nearest image). The pressure of each particle comes from
// `sign(cell)` (+1, −1 or 0) times a magnitude that varies, so only the sign matters.
template <int dim>
struct Lattice {
  Packing<dim> packing;
  ContactNetwork<dim> network;
  std::vector<double> pressure;
  int n;
  int index(std::array<int, dim> c) const {
    int k = 0;
    for (int d = dim - 1; d >= 0; --d) k = k * n + ((c[d] % n) + n) % n;
    return k;
  }
};

template <int dim>
Lattice<dim> lattice(int n, std::array<bool, dim> periodic,
                     const std::function<int(const std::array<int, dim>&)>& sign) {
  Lattice<dim> lat;
  lat.n = n;
  lat.packing.box.min = Vec<dim>::Zero();
  lat.packing.box.max = Vec<dim>::Constant(n);
  lat.packing.box.periodic = periodic;
  int total = 1;
  for (int d = 0; d < dim; ++d) total *= n;
  std::vector<std::array<int, dim>> cells(total);
  for (int k = 0; k < total; ++k) {
    int rest = k;
    for (int d = 0; d < dim; ++d) {
      cells[k][d] = rest % n;
      rest /= n;
    }
    Vec<dim> c;
    for (int d = 0; d < dim; ++d) c[d] = cells[k][d] + 0.5;
    lat.packing.add(c, 0.5);
    lat.pressure.push_back(sign(cells[k]) * (1.0 + 0.1 * (k % 7)));
  }
  for (int k = 0; k < total; ++k)
    for (int d = 0; d < dim; ++d) {
      std::array<int, dim> up = cells[k];
      if (++up[d] == n && !periodic[d]) continue;
      const int j = lat.index(up);
      const Vec<dim> e = Vec<dim>::Unit(d);
      lat.network.add(k, j, Vec<dim>(lat.packing.center[k] + 0.5 * e), e, e, Vec<dim>(-e),
                      ContactKind::contact);
    }
  return lat;
}

template <int dim>
PressurePhases<dim> phases(const Lattice<dim>& lat, const PressurePhaseOptions& opt = {}) {
  return pressure_phases(lat.packing, lat.network, lat.pressure, opt);
}

using B2 = std::array<bool, 2>;
using C2 = std::array<int, 2>;

}  // namespace

TEST(PressurePhases, StripSpansXOnly) {
  // Row 4 compressed, the rest in tension, walls on all sides.
  const auto lat = lattice<2>(10, {false, false}, [](const C2& c) { return c[1] == 4 ? 1 : -1; });
  const auto ph = phases(lat);
  EXPECT_EQ(ph.positive.particles, 10u);
  EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({10}));
  EXPECT_EQ(ph.positive.largest_percolates, B2({true, false}));
  EXPECT_DOUBLE_EQ(ph.positive.largest_fraction, 1.0);
  // Rows 5..9 (touching the top only) and rows 0..3 (bottom only).
  EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({50, 40}));
  EXPECT_EQ(ph.negative.percolates[0], B2({true, false}));
  EXPECT_EQ(ph.negative.percolates[1], B2({true, false}));
  EXPECT_EQ(ph.negative.cluster[lat.index({3, 9})], 0);
  EXPECT_EQ(ph.negative.cluster[lat.index({3, 0})], 1);
  EXPECT_EQ(ph.negative.cluster[lat.index({3, 4})], -1);
  EXPECT_EQ(ph.neutral_particles, 0u);
  EXPECT_EQ(ph.contacts, 180u);
  EXPECT_EQ(ph.interface_contacts, 20u);
  EXPECT_DOUBLE_EQ(ph.interface_fraction, 20.0 / 180.0);
}

TEST(PressurePhases, PeriodicBandWrapsAlongItsAxisOnly) {
  // Same band, periodic box: it wraps along x. The tension phase is one cluster of 90 that
  // spans every row but row 4, through the periodic y face — yet it cannot wind around y.
  const auto lat = lattice<2>(10, {true, true}, [](const C2& c) { return c[1] == 4 ? 1 : -1; });
  const auto ph = phases(lat);
  EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({10}));
  EXPECT_EQ(ph.positive.largest_percolates, B2({true, false}));
  EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({90}));
  EXPECT_EQ(ph.negative.largest_percolates, B2({true, false}));
  EXPECT_EQ(ph.contacts, 200u);
  EXPECT_DOUBLE_EQ(ph.interface_fraction, 0.1);
}

TEST(PressurePhases, BlobDoesNotSpanAndItsSurroundingsDo) {
  auto blob = [](int x0, int y0) {
    return [=](const C2& c) {
      const int dx = (c[0] - x0 + 10) % 10, dy = (c[1] - y0 + 10) % 10;
      return dx < 3 && dy < 3 ? 1 : -1;
    };
  };
  {
    const auto ph = phases(lattice<2>(10, {false, false}, blob(3, 3)));
    EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({9}));
    EXPECT_EQ(ph.positive.largest_percolates, B2({false, false}));
    EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({91}));
    EXPECT_EQ(ph.negative.largest_percolates, B2({true, true}));
    EXPECT_EQ(ph.interface_contacts, 12u);
  }
  {
    // Periodic, the blob straddling the corner (columns 8, 9, 0; rows 9, 0, 1): it crosses
    // both periodic faces but does not wrap; the matrix around it wraps both ways.
    const auto ph = phases(lattice<2>(10, {true, true}, blob(8, 9)));
    EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({9}));
    EXPECT_EQ(ph.positive.largest_percolates, B2({false, false}));
    EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({91}));
    EXPECT_EQ(ph.negative.largest_percolates, B2({true, true}));
    EXPECT_EQ(ph.interface_contacts, 12u);
  }
}

TEST(PressurePhases, HelicalStaircaseWrapsBothAxes) {
  // Positive where (x − y) mod 10 ∈ {0, 1}: a connected staircase of winding (1, 1); the
  // negative band between its turns winds the same way.
  const auto lat = lattice<2>(10, {true, true}, [](const C2& c) {
    const int k = ((c[0] - c[1]) % 10 + 10) % 10;
    return k <= 1 ? 1 : -1;
  });
  const auto ph = phases(lat);
  EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({20}));
  EXPECT_EQ(ph.positive.largest_percolates, B2({true, true}));
  EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({80}));
  EXPECT_EQ(ph.negative.largest_percolates, B2({true, true}));
}

TEST(PressurePhases, MixedBoxUsesWrappingOnPeriodicAndFacesOnWalledAxes) {
  // x periodic, y between walls; column 2 compressed: it spans y (wall to wall) and not x.
  // The rest joins across the periodic x face into one cluster that spans y but cannot wind
  // around x (column 2 is in the way).
  const auto ph =
      phases(lattice<2>(10, {true, false}, [](const C2& c) { return c[0] == 2 ? 1 : -1; }));
  EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({10}));
  EXPECT_EQ(ph.positive.largest_percolates, B2({false, true}));
  EXPECT_EQ(ph.negative.sizes, std::vector<std::size_t>({90}));
  EXPECT_EQ(ph.negative.largest_percolates, B2({false, true}));
}

TEST(PressurePhases, InactiveContactsAndNeutralParticlesBreakClusters) {
  // The strip of the first test, with the contact between columns 4 and 5 of row 4 unloaded
  // and particle (7, 4) without pressure: the strip breaks into 5, 2 and 2 and spans nothing.
  auto lat = lattice<2>(10, {false, false}, [](const C2& c) {
    if (c[1] == 4) return c[0] == 7 ? 0 : 1;
    return -1;
  });
  const int i = lat.index({4, 4}), j = lat.index({5, 4});
  for (std::size_t c = 0; c < lat.network.size(); ++c)
    if (lat.network.pairs[c] == std::array<int, 2>{i, j}) lat.network.normal_force[c] = 0;
  const auto ph = phases(lat);
  EXPECT_EQ(ph.neutral_particles, 1u);
  EXPECT_EQ(ph.contacts, 179u);
  EXPECT_EQ(ph.positive.sizes, std::vector<std::size_t>({5, 2, 2}));
  for (const auto& p : ph.positive.percolates) EXPECT_EQ(p, B2({false, false}));
  EXPECT_EQ(ph.interface_contacts, 18u);  // (7, 4) is in neither phase
}

TEST(PressurePhases, CubicColumnWrapsOrSpansAlongZOnly) {
  using C3 = std::array<int, 3>;
  using B3 = std::array<bool, 3>;
  auto column = [](const C3& c) { return c[0] == 1 && c[1] == 2 ? 1 : -1; };
  const auto periodic = phases(lattice<3>(4, {true, true, true}, column));
  EXPECT_EQ(periodic.positive.sizes, std::vector<std::size_t>({4}));
  EXPECT_EQ(periodic.positive.largest_percolates, B3({false, false, true}));
  EXPECT_EQ(periodic.negative.sizes, std::vector<std::size_t>({60}));
  EXPECT_EQ(periodic.negative.largest_percolates, B3({true, true, true}));
  EXPECT_EQ(periodic.interface_contacts, 16u);
  const auto walled = phases(lattice<3>(4, {false, false, false}, column));
  EXPECT_EQ(walled.positive.largest_percolates, B3({false, false, true}));
  EXPECT_EQ(walled.negative.largest_percolates, B3({true, true, true}));
}

TEST(PressurePhases, FaceDistanceDecidesWhatTouchesAFace) {
  // Strip along x of particles whose surfaces stop 0.3 short of the x faces: spans with a
  // face distance of 0.3, not with 0.2.
  Packing<2> pk;
  pk.box.max = Vec<2>(5.6, 3);
  ContactNetwork<2> net;
  for (int k = 0; k < 5; ++k) pk.add(Vec<2>(0.8 + k, 1.5), 0.5);
  for (int k = 0; k < 4; ++k)
    net.add(k, k + 1, Vec<2>(1.3 + k, 1.5), Vec<2>::UnitX(), Vec<2>::UnitX(), Vec<2>(-1, 0),
            ContactKind::contact);
  const std::vector<double> p(5, 1.0);
  PressurePhaseOptions opt;
  opt.face_distance = 0.3 + 1e-12;
  EXPECT_TRUE(pressure_phases(pk, net, p, opt).positive.largest_percolates[0]);
  opt.face_distance = 0.2;
  EXPECT_FALSE(pressure_phases(pk, net, p, opt).positive.largest_percolates[0]);
  EXPECT_THROW(pressure_phases(pk, net, std::vector<double>(4, 1.0)), InputError);
}
