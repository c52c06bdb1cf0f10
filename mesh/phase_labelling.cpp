#include "mesh/phase_labelling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "mesh/lattice_builder.h"
#include "mesh/solid_domain.h"

namespace forcechain::mesh {

namespace {

// Uniform grid of node indices in compressed rows (counting sort): O(N) build, O(1) per query.
template <int dim>
struct NodeGrid {
  Vec<dim> origin;
  double cell = 1;
  std::array<long, dim> n{};
  std::vector<std::size_t> start;
  std::vector<int> nodes;

  NodeGrid(const std::vector<Vec<dim>>& x, const Box<dim>& box, double cell_size)
      : origin(box.min), cell(cell_size) {
    std::size_t cells = 1;
    for (int d = 0; d < dim; ++d) {
      n[d] = std::max<long>(1, static_cast<long>(std::ceil(box.extent()[d] / cell)));
      cells *= std::size_t(n[d]);
    }
    start.assign(cells + 1, 0);
    std::vector<std::size_t> key(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      std::array<long, dim> c;
      for (int d = 0; d < dim; ++d) c[d] = coord(x[k][d], d);
      key[k] = index(c);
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
  // Row-major with x fastest: (iz·n_y + iy)·n_x + ix.
  std::size_t index(const std::array<long, dim>& c) const {
    long i = 0;
    for (int d = dim - 1; d >= 0; --d) i = i * n[d] + c[d];
    return std::size_t(i);
  }
  // Calls f(node) for the nodes in the cells that meet [lo, hi], cells in index order.
  template <class F>
  void for_each_in(const Vec<dim>& lo, const Vec<dim>& hi, F&& f) const {
    std::array<long, dim> first, last, c;
    for (int d = 0; d < dim; ++d) {
      first[d] = c[d] = coord(lo[d], d);
      last[d] = coord(hi[d], d);
    }
    while (true) {
      const std::size_t i = index(c);
      for (std::size_t k = start[i]; k < start[i + 1]; ++k) f(nodes[k]);
      int d = 0;
      while (d < dim && c[d] == last[d]) c[d] = first[d], ++d;
      if (d == dim) return;
      ++c[d];
    }
  }
};

// (V/N)^(1/dim): the side of a node's share of the box.
template <int dim>
double mean_node_spacing(double box_volume, std::size_t nodes) {
  const double per_node = box_volume / double(nodes);
  return dim == 2 ? std::sqrt(per_node) : std::cbrt(per_node);
}

// Particle containing each node (−1 if none): |x − c_i| < r_i, the smallest power distance
// |x − c|² − r² where particles overlap (the regular triangulation's rule).
template <int dim>
std::vector<int> particle_of_nodes(const LatticeGeometry<dim>& lattice,
                                   const Packing<dim>& packing) {
  std::vector<int> particle(lattice.nodes(), -1);
  const double r_max = packing.max_radius();
  if (packing.size() == 0 || r_max <= 0) return particle;
  std::vector<double> best(lattice.nodes(), 0.0);
  // Cells of the largest radius, so that a particle visits at most 3^dim of them, but no more
  // cells than nodes (spheres far smaller than the box must not cost a grid of (L/r)³).
  const NodeGrid<dim> grid(
      lattice.node_position, lattice.box,
      std::max({r_max, lattice.box.extent().maxCoeff() * 1e-6,
                mean_node_spacing<dim>(lattice.box.volume(), lattice.nodes())}));
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const Vec<dim>& c = packing.center[i];
    const double r = packing.radius[i];
    const Vec<dim> reach = Vec<dim>::Constant(r);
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

// The message for a target ρ^m beyond what the bridges can fill: the entry, the value, the
// limit and why it is one (above the whole pore space 1 − ρ^p, or within it but out of the
// bridges' reach).
std::string matrix_fraction_beyond_bridges(double target, double available, double pore_space,
                                           double gap_ratio) {
  std::ostringstream s;
  s << "lattice: \"Matrix volume fraction\" = " << target << " exceeds the pore fraction "
    << available << " that bridges can fill in this packing (";
  if (target > pore_space)
    s << "it exceeds even the whole pore space, 1 − ρ^p = " << pore_space
      << " of the lattice's box";
  else
    s << "the pores are 1 − ρ^p = " << pore_space << " of the lattice's box, but a bridge "
      << "joins only a pair closer than \"Bridge maximum gap\" = " << gap_ratio
      << " of the smaller diameter and is at most as wide as the smaller particle";
  s << "): expected at most " << available << ", or \"Fill pores\" = true";
  return s.str();
}

}  // namespace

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
    if (target - layout.pore_fraction_available > p.tolerance * target)
      throw InputError(matrix_fraction_beyond_bridges(target, layout.pore_fraction_available,
                                                      1 - particles / box_volume,
                                                      p.bridge_max_gap_ratio));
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

template <int dim>
LabellingReport label_phases(LatticeGeometry<dim>& lattice, const Packing<dim>& packing,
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
  const std::vector<std::array<int, 2>> pairs =
      bridge_candidate_pairs(packing, p.bridge_max_gap_ratio);
  const double infinite = std::numeric_limits<double>::infinity();
  std::vector<double> critical(n_nodes, infinite);
  std::vector<int> critical_pair(n_nodes, -1);
  if (!pairs.empty() && n_nodes > 0) {
    const NodeGrid<dim> grid(lattice.node_position, lattice.box,
                             2 * mean_node_spacing<dim>(box_volume, n_nodes));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto [i, j] = pairs[k];
      const Vec<dim>& ci = packing.center[std::size_t(i)];
      const Vec<dim>& cj = packing.center[std::size_t(j)];
      const BridgeAxis<dim> bridge(
          ci, cj, std::min(packing.radius[std::size_t(i)], packing.radius[std::size_t(j)]));
      if (bridge.length <= 0) continue;
      const Vec<dim> reach = bridge.cross_section_reach(p.max_width_factor * bridge.radius);
      grid.for_each_in(ci.cwiseMin(cj) - reach, ci.cwiseMax(cj) + reach, [&](int n) {
        if (lattice.node_particle[std::size_t(n)] >= 0) return;
        const double w = bridge.width_factor_reaching(lattice.node_position[std::size_t(n)]);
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
      double particle_volume = 0;  // the lattice's own: its pores are what its cells can fill
      for (std::size_t n = 0; n < n_nodes; ++n)
        if (lattice.node_particle[n] >= 0) particle_volume += lattice.node_volume[n];
      throw InputError(
          matrix_fraction_beyond_bridges(p.matrix_volume_fraction, report.pore_fraction_available,
                                         1 - particle_volume / box_volume, p.bridge_max_gap_ratio));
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
    const Vec<dim>&xa = lattice.node_position[std::size_t(a)],
          &xb = lattice.node_position[std::size_t(b)];
    for (int end = 0; end < 2; ++end) {
      const int i = lattice.node_particle[std::size_t(end == 0 ? a : b)];
      if (i >= 0)
        lattice.bond_particle_length[k][std::size_t(end)] = segment_length_in_ball<dim>(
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
      lattice.bridge_pairs.push_back(pairs[k]);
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
        ball_box_intersection_volume(packing.center[i], packing.radius[i], lattice.box);
  report.matrix_volume_fraction = matrix_volume / box_volume;
  report.particle_volume_error =
      exact_particle_volume > 0 ? (particle_volume - exact_particle_volume) / exact_particle_volume
                                : 0.0;
  report.width_factor = w;
  report.bridges = lattice.bridge_pairs.size();
  for (bool contact : lattice.bond_is_contact) report.contact_bonds += contact ? 1 : 0;
  return report;
}

template LabellingReport label_phases<2>(LatticeGeometry<2>&, const Packing<2>&,
                                         const LabellingParameters&);
template LabellingReport label_phases<3>(LatticeGeometry<3>&, const Packing<3>&,
                                         const LabellingParameters&);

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
bool anchor_corner_in_loaded_piece(LatticeGeometry<dim>& lattice) {
  auto& sets = lattice.boundary_nodes;
  const auto corner = sets.find("corner"), bottom = sets.find("bottom"), top = sets.find("top");
  if (corner == sets.end() || bottom == sets.end() || top == sets.end() || top->second.empty())
    return false;
  const ConnectivityReport<dim> reaching_top = find_floating_pieces(lattice, {"top"});
  if (corner->second.size() == 1 && !reaching_top.node_is_floating[std::size_t(corner->second[0])])
    return false;
  std::vector<int> loaded_bottom;
  for (int n : bottom->second)
    if (!reaching_top.node_is_floating[std::size_t(n)]) loaded_bottom.push_back(n);
  if (loaded_bottom.empty()) return false;
  corner->second = {corner_node(lattice, loaded_bottom)};
  return true;
}

template bool anchor_corner_in_loaded_piece<2>(LatticeGeometry<2>&);
template bool anchor_corner_in_loaded_piece<3>(LatticeGeometry<3>&);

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
