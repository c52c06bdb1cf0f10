#include "mesh/phase_labelling.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "mesh/solid_domain.h"

namespace forcechain::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WeightedPoint = K::Weighted_point_2;
using RVb =
    CGAL::Triangulation_vertex_base_with_info_2<int, K,
                                                CGAL::Regular_triangulation_vertex_base_2<K>>;
using RFb = CGAL::Regular_triangulation_face_base_2<K>;
using RTds = CGAL::Triangulation_data_structure_2<RVb, RFb>;
using Regular = CGAL::Regular_triangulation_2<K, RTds>;

struct Pair {
  int i, j;
};

// Eligible neighbour pairs (i < j): edges of the regular triangulation of the centres with
// weights r² (the power diagram separates disks at their radical line, so every pair that a
// bridge could join without crossing a third particle is an edge), with gap below
// ratio·min(d_i, d_j). Particles hidden in the regular triangulation (inside the union of
// others) get no bridge.
std::vector<Pair> neighbour_pairs(const Packing<2>& packing, double max_gap_ratio) {
  std::vector<Pair> pairs;
  if (packing.size() < 2) return pairs;
  std::vector<std::pair<WeightedPoint, int>> sites;
  sites.reserve(packing.size());
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const auto& c = packing.center[i];
    const double r = packing.radius[i];
    sites.emplace_back(WeightedPoint(K::Point_2(c[0], c[1]), r * r), int(i));
  }
  Regular rt;
  rt.insert(sites.begin(), sites.end());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    int i = e->first->vertex(Regular::cw(e->second))->info();
    int j = e->first->vertex(Regular::ccw(e->second))->info();
    if (i > j) std::swap(i, j);
    const double ri = packing.radius[std::size_t(i)], rj = packing.radius[std::size_t(j)];
    const double gap =
        (packing.center[std::size_t(j)] - packing.center[std::size_t(i)]).norm() - ri - rj;
    if (gap < max_gap_ratio * 2 * std::min(ri, rj)) pairs.push_back({i, j});
  }
  std::sort(pairs.begin(), pairs.end(),
            [](Pair a, Pair b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return pairs;
}

// Uniform grid of node indices in compressed rows (counting sort): O(N) build, O(1) per query.
struct NodeGrid {
  Vec<2> origin;
  double cell = 1;
  std::array<long, 2> n{};
  std::vector<std::size_t> start;
  std::vector<int> nodes;

  NodeGrid(const std::vector<Vec<2>>& x, const Box<2>& box, double cell_size)
      : origin(box.min), cell(cell_size) {
    for (int d = 0; d < 2; ++d)
      n[d] = std::max<long>(1, static_cast<long>(std::ceil(box.extent()[d] / cell)));
    start.assign(std::size_t(n[0] * n[1]) + 1, 0);
    std::vector<std::size_t> key(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      key[k] = index(coord(x[k][0], 0), coord(x[k][1], 1));
      ++start[key[k] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    nodes.resize(x.size());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < x.size(); ++k) nodes[fill[key[k]]++] = int(k);
  }
  long coord(double v, int d) const {
    return std::clamp<long>(static_cast<long>(std::floor((v - origin[d]) / cell)), 0, n[d] - 1);
  }
  std::size_t index(long ix, long iy) const { return std::size_t(iy * n[0] + ix); }
  // Calls f(node) for the nodes in the cells that meet [lo, hi].
  template <class F>
  void for_each_in(const Vec<2>& lo, const Vec<2>& hi, F&& f) const {
    for (long iy = coord(lo[1], 1); iy <= coord(hi[1], 1); ++iy)
      for (long ix = coord(lo[0], 0); ix <= coord(hi[0], 0); ++ix) {
        const std::size_t c = index(ix, iy);
        for (std::size_t k = start[c]; k < start[c + 1]; ++k) f(nodes[k]);
      }
  }
};

// Particle containing each node (−1 if none): |x − c_i| < r_i, the smallest power distance
// |x − c|² − r² where particles overlap (the regular triangulation's rule).
std::vector<int> particle_of_nodes(const LatticeGeometry<2>& lattice, const Packing<2>& packing) {
  std::vector<int> particle(lattice.nodes(), -1);
  const double r_max = packing.max_radius();
  if (packing.size() == 0 || r_max <= 0) return particle;
  std::vector<double> best(lattice.nodes(), 0.0);
  const NodeGrid grid(lattice.node_position, lattice.box,
                      std::max(r_max, lattice.box.extent().maxCoeff() * 1e-6));
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const Vec<2>& c = packing.center[i];
    const double r = packing.radius[i];
    const Vec<2> reach = Vec<2>::Constant(r);
    if (!lattice.box.contains(c, r)) continue;  // cannot reach a node of the box
    grid.for_each_in(c - reach, c + reach, [&](int n) {
      const double power = (lattice.node_position[std::size_t(n)] - c).squaredNorm() - r * r;
      if (power < 0 && (particle[std::size_t(n)] < 0 || power < best[std::size_t(n)])) {
        particle[std::size_t(n)] = int(i);
        best[std::size_t(n)] = power;
      }
    });
  }
  return particle;
}

// Signed area of (disk of radius r at the origin) ∩ (triangle 0, a, b): the segment ab is cut
// at its crossings with the circle; each piece inside contributes a triangle, each piece
// outside a circular sector.
double disk_triangle_area(const Vec<2>& a, const Vec<2>& b, double r) {
  const Vec<2> d = b - a;
  const double A = d.squaredNorm(), B = a.dot(d), C = a.squaredNorm() - r * r;
  std::vector<double> t = {0.0};
  const double disc = B * B - A * C;
  if (A > 0 && disc > 0) {
    const double sq = std::sqrt(disc);
    for (double root : {(-B - sq) / A, (-B + sq) / A})
      if (root > 0 && root < 1) t.push_back(root);
  }
  t.push_back(1.0);
  double area = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const Vec<2> p = a + t[k] * d, q = a + t[k + 1] * d;
    const double cross = p[0] * q[1] - p[1] * q[0];
    if ((0.5 * (p + q)).squaredNorm() <= r * r)
      area += 0.5 * cross;
    else
      area += 0.5 * r * r * std::atan2(cross, p.dot(q));
  }
  return area;
}

}  // namespace

std::vector<std::array<int, 2>> bridge_candidate_pairs(const Packing<2>& packing,
                                                       double max_gap_ratio) {
  std::vector<std::array<int, 2>> pairs;
  for (const Pair& p : neighbour_pairs(packing, max_gap_ratio)) pairs.push_back({p.i, p.j});
  return pairs;
}

BridgeLayout layout_bridges(const Packing<2>& packing, const Box<2>& box,
                            const LabellingParameters& p, double row) {
  BridgeLayout layout;
  layout.pairs = bridge_candidate_pairs(packing, p.bridge_max_gap_ratio);
  const double box_volume = box.volume();
  const double particles = SolidDomain(packing, box, {}, 0).area(row);
  auto matrix_fraction = [&](double w) {
    return w > 0 ? (SolidDomain(packing, box, layout.pairs, w).area(row) - particles) / box_volume
                 : 0.0;
  };
  layout.pore_fraction_available = matrix_fraction(p.max_width_factor);
  if (p.fill_pores) {
    layout.width_factor = p.max_width_factor;
  } else if (p.matrix_volume_fraction > 0) {
    const double target = p.matrix_volume_fraction;
    if (target - layout.pore_fraction_available > p.tolerance * target) {
      std::ostringstream s;
      s << "lattice: \"Matrix volume fraction\" = " << target << " exceeds the pore fraction "
        << layout.pore_fraction_available << " that bridges can fill in this packing";
      throw InputError(s.str());
    }
    // ρ^m(w) is continuous and non-decreasing: regula falsi with the Illinois step (a dozen
    // evaluations of the area where bisection takes forty), to 1e-12 of the target (the
    // bridges then match it to round-off, not to the tolerance).
    double lo = 0, hi = p.max_width_factor;
    double f_lo = -target, f_hi = layout.pore_fraction_available - target;
    int side = 0;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * p.max_width_factor; ++k) {
      const double w = f_hi > f_lo ? (lo * f_hi - hi * f_lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
      const double f = matrix_fraction(w) - target;
      if (std::abs(f) <= 1e-12 * target) {
        lo = hi = w;
        break;
      }
      if (f < 0) {
        lo = w;
        f_lo = f;
        if (side < 0) f_hi *= 0.5;
        side = -1;
      } else {
        hi = w;
        f_hi = f;
        if (side > 0) f_lo *= 0.5;
        side = 1;
      }
    }
    layout.width_factor = 0.5 * (lo + hi);
  }
  layout.matrix_volume_fraction = matrix_fraction(layout.width_factor);
  return layout;
}

double segment_length_in_disk(const Vec<2>& a, const Vec<2>& b, const Vec<2>& center,
                              double radius) {
  // |a + t d − c|² = r² for t in [0, 1]: the chord's parameters, clipped to the segment.
  const Vec<2> d = b - a, f = a - center;
  const double A = d.squaredNorm(), B = f.dot(d), C = f.squaredNorm() - radius * radius;
  const double disc = B * B - A * C;
  if (!(A > 0) || disc <= 0) return 0;
  const double sq = std::sqrt(disc);
  const double t0 = std::max(0.0, (-B - sq) / A), t1 = std::min(1.0, (-B + sq) / A);
  return t1 > t0 ? (t1 - t0) * std::sqrt(A) : 0.0;
}

double disk_box_intersection_area(const Vec<2>& center, double radius, const Box<2>& box) {
  if (box.contains(center) && (center - box.min).minCoeff() >= radius &&
      (box.max - center).minCoeff() >= radius)
    return M_PI * radius * radius;
  const Vec<2> corner[4] = {box.min - center, Vec<2>(box.max[0], box.min[1]) - center,
                            box.max - center, Vec<2>(box.min[0], box.max[1]) - center};
  double area = 0;
  for (int k = 0; k < 4; ++k) area += disk_triangle_area(corner[k], corner[(k + 1) % 4], radius);
  return area;
}

template <>
LabellingReport label_phases<2>(LatticeGeometry<2>& lattice, const Packing<2>& packing,
                                const LabellingParameters& p) {
  {
    std::ostringstream s;
    s << "lattice: \"Matrix volume fraction\" = " << p.matrix_volume_fraction
      << " must be in [0, 1)";
    require_input(p.fill_pores || (p.matrix_volume_fraction >= 0 && p.matrix_volume_fraction < 1),
                  s.str());
  }
  require_input(p.bridge_max_gap_ratio >= 0,
                "lattice: \"Bridge max gap ratio\" must be non-negative");
  require_input(p.tolerance > 0, "lattice: \"Matrix volume fraction tolerance\" must be positive");
  require_input(p.max_width_factor > 0, "lattice: \"Max bridge width factor\" must be positive");
  const std::size_t n_nodes = lattice.nodes();
  const double box_volume = lattice.box.volume();

  LabellingReport report;
  report.target_matrix_volume_fraction = p.matrix_volume_fraction;
  lattice.node_particle = particle_of_nodes(lattice, packing);

  // Critical width of each free node: the smallest w at which some bridge reaches it.
  const std::vector<Pair> pairs = neighbour_pairs(packing, p.bridge_max_gap_ratio);
  const double infinite = std::numeric_limits<double>::infinity();
  std::vector<double> critical(n_nodes, infinite);
  std::vector<int> critical_pair(n_nodes, -1);
  if (!pairs.empty() && n_nodes > 0) {
    const NodeGrid grid(lattice.node_position, lattice.box,
                        2 * std::sqrt(box_volume / double(n_nodes)));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const Vec<2>& ci = packing.center[std::size_t(pairs[k].i)];
      const Vec<2>& cj = packing.center[std::size_t(pairs[k].j)];
      const double length = (cj - ci).norm();
      if (length <= 0) continue;
      const Vec<2> axis = (cj - ci) / length;
      const Vec<2> normal(-axis[1], axis[0]);
      const double r_min = std::min(packing.radius[std::size_t(pairs[k].i)],
                                    packing.radius[std::size_t(pairs[k].j)]);
      const double half_width = p.max_width_factor * r_min;
      const Vec<2> lo = ci.cwiseMin(cj) - half_width * normal.cwiseAbs();
      const Vec<2> hi = ci.cwiseMax(cj) + half_width * normal.cwiseAbs();
      grid.for_each_in(lo, hi, [&](int n) {
        if (lattice.node_particle[std::size_t(n)] >= 0) return;
        const Vec<2> d = lattice.node_position[std::size_t(n)] - ci;
        const double s = d.dot(axis);
        if (s < 0 || s > length) return;
        const double w = std::abs(d.dot(normal)) / r_min;
        if (w <= p.max_width_factor && w < critical[std::size_t(n)]) {
          critical[std::size_t(n)] = w;
          critical_pair[std::size_t(n)] = int(k);
        }
      });
    }
  }

  // ρ^m(w) = Σ_{critical ≤ w} V / box volume is a non-decreasing step function of w, known
  // exactly once the critical widths are sorted: the bisection below runs on its sorted
  // steps (std::upper_bound) in O(log N) and lands on the step that crosses the target. This
  // beats bisecting on w with a re-labelling of every bridge per step, which costs a pass over
  // all bridge nodes per step and converges on w only to a tolerance, not to the node.
  std::vector<int> order;
  for (std::size_t n = 0; n < n_nodes; ++n)
    if (critical[n] < infinite) order.push_back(int(n));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return critical[std::size_t(a)] != critical[std::size_t(b)]
               ? critical[std::size_t(a)] < critical[std::size_t(b)]
               : a < b;
  });
  // Steps: groups of equal critical width (a cut never splits a group, so "matrix ⇔
  // critical ≤ w" holds exactly); cumulative[g] = volume of the groups 0..g.
  std::vector<double> step_width, cumulative;
  {
    double sum = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      sum += lattice.node_volume[std::size_t(order[k])];
      const bool last_of_group = k + 1 == order.size() || critical[std::size_t(order[k + 1])] !=
                                                              critical[std::size_t(order[k])];
      if (last_of_group) {
        step_width.push_back(critical[std::size_t(order[k])]);
        cumulative.push_back(sum);
      }
    }
  }
  const double available = cumulative.empty() ? 0.0 : cumulative.back();
  report.pore_fraction_available = available / box_volume;

  std::size_t steps = 0;  // number of groups that become matrix
  if (p.given_width_factor >= 0) {
    // The lattice was built over these bridges: every node within them is matrix.
    steps =
        std::size_t(std::upper_bound(step_width.begin(), step_width.end(), p.given_width_factor) -
                    step_width.begin());
  } else if (p.fill_pores) {
    steps = step_width.size();
  } else if (p.matrix_volume_fraction > 0) {
    const double target = p.matrix_volume_fraction * box_volume;
    if (target - available > p.tolerance * target) {
      std::ostringstream s;
      s << "lattice: \"Matrix volume fraction\" = " << p.matrix_volume_fraction
        << " exceeds the pore fraction " << report.pore_fraction_available
        << " that bridges can fill in this packing";
      throw InputError(s.str());
    }
    // First step whose cumulative volume reaches the target, or the one before if closer.
    std::size_t g = std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), target) -
                                cumulative.begin());
    if (g == cumulative.size()) g = cumulative.size() - 1;
    steps = g + 1;
    if (g > 0 && std::abs(cumulative[g - 1] - target) < std::abs(cumulative[g] - target)) steps = g;
    const double reached = cumulative[steps - 1];
    if (std::abs(reached - target) > p.tolerance * target) {
      std::ostringstream s;
      s << "lattice: \"Matrix volume fraction\" = " << p.matrix_volume_fraction
        << " cannot be reached to the relative tolerance " << p.tolerance
        << " on this lattice (closest " << reached / box_volume
        << "): refine the lattice or raise \"Matrix fraction tolerance\"";
      throw InputError(s.str());
    }
  }
  const double w = p.given_width_factor >= 0 ? p.given_width_factor
                   : steps == 0              ? 0.0
                                             : step_width[steps - 1];

  // Phases.
  lattice.node_phase.assign(n_nodes, NodePhase::void_space);
  lattice.node_bridge.assign(n_nodes, -1);
  for (std::size_t n = 0; n < n_nodes; ++n) {
    if (lattice.node_particle[n] >= 0) {
      lattice.node_phase[n] = NodePhase::particle;
    } else if (steps > 0 && critical[n] <= w) {
      lattice.node_phase[n] = NodePhase::matrix;
      lattice.node_bridge[n] = critical_pair[n];
    }
  }

  // Bonds.
  const std::size_t n_bonds = lattice.bonds();
  lattice.bond_kind.assign(n_bonds, BondKind::matrix);
  lattice.bond_is_contact.assign(n_bonds, false);
  std::vector<bool> keep_bond(n_bonds, true);
  for (std::size_t k = 0; k < n_bonds; ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    const NodePhase pa = lattice.node_phase[std::size_t(a)],
                    pb = lattice.node_phase[std::size_t(b)];
    if (pa == NodePhase::void_space || pb == NodePhase::void_space) {
      keep_bond[k] = false;
    } else if (pa == NodePhase::particle && pb == NodePhase::particle) {
      const bool same =
          lattice.node_particle[std::size_t(a)] == lattice.node_particle[std::size_t(b)];
      lattice.bond_kind[k] = same ? BondKind::particle : BondKind::interface;
      lattice.bond_is_contact[k] = !same;
    } else if (pa == NodePhase::matrix && pb == NodePhase::matrix) {
      lattice.bond_kind[k] = BondKind::matrix;
    } else {
      lattice.bond_kind[k] = BondKind::interface;
    }
  }
  // Where each bond leaves its end nodes' particles (the series bonds' segments).
  lattice.bond_particle_length.assign(n_bonds, {0.0, 0.0});
  for (std::size_t k = 0; k < n_bonds; ++k) {
    if (!keep_bond[k]) continue;
    const auto [a, b] = lattice.bond_nodes[k];
    const Vec<2>&xa = lattice.node_position[std::size_t(a)],
          &xb = lattice.node_position[std::size_t(b)];
    for (int end = 0; end < 2; ++end) {
      const int i = lattice.node_particle[std::size_t(end == 0 ? a : b)];
      if (i >= 0)
        lattice.bond_particle_length[k][std::size_t(end)] = segment_length_in_disk(
            xa, xb, packing.center[std::size_t(i)], packing.radius[std::size_t(i)]);
    }
  }
  std::vector<bool> keep_node(n_nodes);
  for (std::size_t n = 0; n < n_nodes; ++n)
    keep_node[n] = lattice.node_phase[n] != NodePhase::void_space;
  const CompactionCounts removed = compact_lattice(lattice, keep_node, keep_bond);
  report.removed_nodes = removed.removed_nodes;
  report.removed_bonds = removed.removed_bonds;

  // Bridges that hold matrix, renumbered in pair order; with a given width, every bridge of
  // the solid the lattice was built over (one thinner than the lattice's spacing may hold no
  // node, and is still the continuum's).
  std::vector<int> bridge_index(pairs.size(), p.given_width_factor > 0 ? 0 : -1);
  for (int b : lattice.node_bridge)
    if (b >= 0) bridge_index[std::size_t(b)] = 0;
  lattice.bridge_pairs.clear();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (bridge_index[k] == 0) {
      bridge_index[k] = int(lattice.bridge_pairs.size());
      lattice.bridge_pairs.push_back({pairs[k].i, pairs[k].j});
    }
  for (int& b : lattice.node_bridge)
    if (b >= 0) b = bridge_index[std::size_t(b)];
  lattice.bridge_width_factor = w;

  // Figures.
  double matrix_volume = 0, particle_volume = 0;
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    if (lattice.node_phase[n] == NodePhase::matrix) {
      matrix_volume += lattice.node_volume[n];
      ++report.matrix_nodes;
    } else if (lattice.node_phase[n] == NodePhase::particle) {
      particle_volume += lattice.node_volume[n];
      ++report.particle_nodes;
    }
  }
  double exact_particle_volume = 0;
  for (std::size_t i = 0; i < packing.size(); ++i)
    exact_particle_volume +=
        disk_box_intersection_area(packing.center[i], packing.radius[i], lattice.box);
  report.matrix_volume_fraction = matrix_volume / box_volume;
  report.particle_volume_error =
      exact_particle_volume > 0 ? (particle_volume - exact_particle_volume) / exact_particle_volume
                                : 0.0;
  report.width_factor = w;
  report.bridges = lattice.bridge_pairs.size();
  for (bool contact : lattice.bond_is_contact) report.contact_bonds += contact ? 1 : 0;
  return report;
}

template <>
LabellingReport label_phases<3>(LatticeGeometry<3>&, const Packing<3>&,
                                const LabellingParameters&) {
  throw InputError("lattice: \"Dimension\" = 3: 3D lattices are not available yet");
}

template <int dim>
ConnectivityReport<dim> find_floating_pieces(const LatticeGeometry<dim>& lattice,
                                             const std::vector<std::string>& anchored_sets) {
  const std::size_t n_nodes = lattice.nodes();
  // Union–find with path halving and union by size.
  std::vector<int> parent(n_nodes), size(n_nodes, 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[std::size_t(x)] != x) {
      parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
      x = parent[std::size_t(x)];
    }
    return x;
  };
  for (const auto& [a, b] : lattice.bond_nodes) {
    int ra = find(a), rb = find(b);
    if (ra == rb) continue;
    if (size[std::size_t(ra)] < size[std::size_t(rb)]) std::swap(ra, rb);
    parent[std::size_t(rb)] = ra;
    size[std::size_t(ra)] += size[std::size_t(rb)];
  }
  ConnectivityReport<dim> report;
  report.node_cluster.assign(n_nodes, -1);
  std::vector<int> root_cluster(n_nodes, -1);
  for (std::size_t n = 0; n < n_nodes; ++n) {
    const int r = find(int(n));
    if (root_cluster[std::size_t(r)] < 0) root_cluster[std::size_t(r)] = int(report.clusters++);
    report.node_cluster[n] = root_cluster[std::size_t(r)];
  }
  std::vector<bool> anchored(report.clusters, false);
  for (const auto& name : anchored_sets) {
    const auto it = lattice.boundary_nodes.find(name);
    if (it == lattice.boundary_nodes.end()) {
      std::ostringstream s;
      s << "lattice: anchored boundary set \"" << name << "\" does not exist; known sets:";
      for (const auto& [known, nodes] : lattice.boundary_nodes) s << " " << known;
      throw InputError(s.str());
    }
    for (int n : it->second) anchored[std::size_t(report.node_cluster[std::size_t(n)])] = true;
  }
  report.floating_clusters = std::size_t(std::count(anchored.begin(), anchored.end(), false));
  report.node_is_floating.assign(n_nodes, false);
  for (std::size_t n = 0; n < n_nodes; ++n)
    if (!anchored[std::size_t(report.node_cluster[n])]) {
      report.node_is_floating[n] = true;
      ++report.floating_nodes;
    }
  return report;
}

template <int dim>
CompactionCounts remove_floating_pieces(LatticeGeometry<dim>& lattice,
                                        const ConnectivityReport<dim>& report) {
  if (report.node_is_floating.size() != lattice.nodes())
    throw std::logic_error("remove_floating_pieces: the report is not of this lattice");
  std::vector<bool> keep(lattice.nodes());
  for (std::size_t n = 0; n < keep.size(); ++n) keep[n] = !report.node_is_floating[n];
  // Anchored clusters keep all their nodes, even a lone anchored node without bonds.
  return compact_lattice(lattice, keep, {}, /*keep_isolated=*/true);
}

template ConnectivityReport<2> find_floating_pieces<2>(const LatticeGeometry<2>&,
                                                       const std::vector<std::string>&);
template ConnectivityReport<3> find_floating_pieces<3>(const LatticeGeometry<3>&,
                                                       const std::vector<std::string>&);
template CompactionCounts remove_floating_pieces<2>(LatticeGeometry<2>&,
                                                    const ConnectivityReport<2>&);
template CompactionCounts remove_floating_pieces<3>(LatticeGeometry<3>&,
                                                    const ConnectivityReport<3>&);

}  // namespace forcechain::mesh
