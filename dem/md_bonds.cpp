#include "dem/md_bonds.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "dem/neighbour_search.h"

namespace forcechain::dem {

namespace {

// Flat checkpoint vectors: indices and flags as doubles (exact below 2^53).
struct Writer {
  std::vector<double>& out;
  void put(double x) { out.push_back(x); }
  template <int n>
  void put(const Eigen::Matrix<double, n, 1>& v) {
    for (int d = 0; d < n; ++d) out.push_back(v[d]);
  }
};

struct Reader {
  const std::vector<double>& in;
  std::size_t at = 0;
  double get() { return in[at++]; }
  template <int n>
  void get(Eigen::Matrix<double, n, 1>& v) {
    for (int d = 0; d < n; ++d) v[d] = in[at++];
  }
};

template <int dim>
constexpr std::size_t values_per_bond = 8 + 5 * dim + 2 * angular_dim<dim>;

// The pair's geometry at its nearest image, with j's velocity including the affine field.
template <int dim>
ContactGeometry<dim> bond_geometry(const MdView<dim>& view, int i, int j, Vec<dim>& branch) {
  branch = nearest_image_branch<dim>(view.position[i], view.position[j], view.box,
                                     view.lees_edwards_offset);
  const Vec<dim> velocity_j = view.velocity[j] + view.velocity_gradient * branch;
  return pair_geometry<dim>(view.position[i], view.position[i] + branch, view.radius[i],
                            view.radius[j], view.velocity[i], velocity_j, view.angular_velocity[i],
                            view.angular_velocity[j], view.mass[i], view.mass[j], view.dt);
}

}  // namespace

template <int dim>
CohesiveBond bond_law(const BondLaw& law, double radius_i, double radius_j) {
  require_input(std::isfinite(law.reference_radius) && law.reference_radius >= 0,
                "cohesive bonds: reference radius = " + figure(law.reference_radius) +
                    " m must be ≥ 0 (0: no scaling)");
  if (law.reference_radius == 0) return CohesiveBond(law.stiffness, law.strength);
  const double s = radius_i * radius_j / (radius_i + radius_j) / law.reference_radius;
  const double s_stiffness = std::pow(s, dim - 2), s_rotation = std::pow(s, dim),
               s_force = std::pow(s, dim - 1);
  BondStiffness k = law.stiffness;
  k.normal *= s_stiffness;
  k.tangential *= s_stiffness;
  k.bending *= s_rotation;
  k.twisting *= s_rotation;
  BondStrength strength = law.strength;
  strength.tensile *= s_force;
  strength.shear *= s_force;
  strength.bending *= s_rotation;
  return CohesiveBond(k, strength);
}

template <int dim>
CohesiveBonds<dim>::CohesiveBonds(const std::vector<Vec<dim>>& positions,
                                  const std::vector<double>& radii, const Box<dim>& box,
                                  double lees_edwards_offset, const BondLaw& law,
                                  double formation_tolerance) {
  require_input(std::isfinite(formation_tolerance) && formation_tolerance >= 0,
                "cohesive bonds: formation tolerance = " + figure(formation_tolerance) +
                    " must be ≥ 0 (gap ≤ tolerance·R* bonds a pair)");
  require_input(positions.size() == radii.size() && !positions.empty(),
                "cohesive bonds: " + std::to_string(positions.size()) + " positions for " +
                    std::to_string(radii.size()) + " radii (expected the same, at least one)");
  // The list holds the pairs with gap < skin; R* ≤ r_max/2, so the skin below covers
  // tolerance·R* with room (a pair touching exactly, gap 0, is listed for tolerance 0 too).
  const double r_max = *std::max_element(radii.begin(), radii.end());
  NeighbourList<dim> list(
      typename NeighbourList<dim>::Parameters{(formation_tolerance + 1e-3) * r_max});
  list.build(positions, radii, box, lees_edwards_offset);
  std::vector<std::pair<int, int>> pairs;
  for (const auto& p : list.pairs()) {
    const Vec<dim> b =
        nearest_image_branch<dim>(positions[p.i], positions[p.j], box, lees_edwards_offset);
    const double ri = radii[p.i], rj = radii[p.j];
    if (b.norm() - ri - rj <= formation_tolerance * ri * rj / (ri + rj))
      pairs.emplace_back(p.i, p.j);
  }
  form(positions, radii, box, lees_edwards_offset, law, std::move(pairs));
}

template <int dim>
CohesiveBonds<dim>::CohesiveBonds(const std::vector<Vec<dim>>& positions,
                                  const std::vector<double>& radii, const Box<dim>& box,
                                  double lees_edwards_offset, const BondLaw& law,
                                  std::vector<std::pair<int, int>> pairs) {
  require_input(positions.size() == radii.size(),
                "cohesive bonds: " + std::to_string(positions.size()) + " positions for " +
                    std::to_string(radii.size()) + " radii");
  const int n = static_cast<int>(positions.size());
  for (auto& p : pairs) {
    require_input(p.first >= 0 && p.first < n && p.second >= 0 && p.second < n,
                  "cohesive bonds: pair (" + std::to_string(p.first) + ", " +
                      std::to_string(p.second) + ") outside the " + std::to_string(n) +
                      " particles");
    require_input(p.first != p.second, "cohesive bonds: pair (" + std::to_string(p.first) + ", " +
                                           std::to_string(p.second) +
                                           ") bonds a particle to itself");
    if (p.first > p.second) std::swap(p.first, p.second);
  }
  std::sort(pairs.begin(), pairs.end());
  const auto twice = std::adjacent_find(pairs.begin(), pairs.end());
  require_input(twice == pairs.end(),
                twice == pairs.end() ? std::string()
                                     : "cohesive bonds: pair (" + std::to_string(twice->first) +
                                           ", " + std::to_string(twice->second) + ") given twice");
  form(positions, radii, box, lees_edwards_offset, law, std::move(pairs));
}

template <int dim>
void CohesiveBonds<dim>::form(const std::vector<Vec<dim>>& positions,
                              const std::vector<double>& radii, const Box<dim>& box,
                              double lees_edwards_offset, const BondLaw& law,
                              std::vector<std::pair<int, int>> pairs) {
  std::sort(pairs.begin(), pairs.end());
  bonds_.clear();
  bonds_.reserve(pairs.size());
  const AngularVec<dim> still = AngularVec<dim>::Zero();
  for (const auto& [i, j] : pairs) {
    require_input(radii[i] > 0 && radii[j] > 0 && std::isfinite(radii[i] + radii[j]),
                  "cohesive bonds: pair (" + std::to_string(i) + ", " + std::to_string(j) +
                      ") has radii " + figure(radii[i]) + ", " + figure(radii[j]) +
                      " m (expected positive)");
    const Vec<dim> b =
        nearest_image_branch<dim>(positions[i], positions[j], box, lees_edwards_offset);
    // Only the overlap and the normal matter for the formation (velocities, masses unused).
    const ContactGeometry<dim> g =
        pair_geometry<dim>(positions[i], positions[i] + b, radii[i], radii[j], Vec<dim>::Zero(),
                           Vec<dim>::Zero(), still, still, 1, 1, 0);
    Bond bond{i,  j,         bond_law<dim>(law, radii[i], radii[j]), CohesiveBond::form<dim>(g),
              {}, g.overlap, Vec<dim>(positions[i] + g.lever_i),     b};
    bonds_.push_back(bond);
  }
  collect_intact();
}

template <int dim>
void CohesiveBonds<dim>::collect_intact() {
  intact_pairs_.clear();
  for (const auto& b : bonds_)
    if (!b.state.broken) intact_pairs_.emplace_back(b.i, b.j);
  ++revision_;
}

template <int dim>
Mat<dim> CohesiveBonds<dim>::add_forces(const MdView<dim>& view, std::vector<Vec<dim>>& force,
                                        std::vector<AngularVec<dim>>& torque) {
  Mat<dim> moment_sum = Mat<dim>::Zero();
  bool broke = false;
  for (auto& bond : bonds_) {
    if (bond.state.broken) continue;
    const int i = bond.i, j = bond.j;
    Vec<dim> branch;
    const ContactGeometry<dim> g = bond_geometry<dim>(view, i, j, branch);
    BondForce<dim> f;
    if (view.dt > 0) {
      f = bond.law.force(g, bond.state);
    } else {
      BondState<dim> trial = bond.state;  // dt = 0: no history advances, nothing breaks
      f = bond.law.force(g, trial);
    }
    bond.force = f;
    bond.overlap = g.overlap;
    bond.point = view.position[i] + g.lever_i;
    bond.branch = branch;
    if (bond.state.broken) {
      broke = true;
      continue;
    }
    const Vec<dim> fi = -f.normal_force * g.normal + f.tangential_force;
    force[i] += fi;
    force[j] -= fi;
    torque[i] += moment<dim>(g.lever_i, fi) + f.moment;
    torque[j] += moment<dim>(g.lever_j, Vec<dim>(-fi)) - f.moment;
    moment_sum.noalias() += fi * branch.transpose();
  }
  if (broke) collect_intact();  // the contact laws take these pairs back
  return moment_sum;
}

template <int dim>
double CohesiveBonds<dim>::energy() const {
  double e = 0;
  for (const auto& bond : bonds_) {
    if (bond.state.broken) continue;
    const BondStiffness& k = bond.law.stiffness();
    const double stretch = bond.overlap - bond.state.rest_overlap;
    e += 0.5 * k.normal * stretch * stretch;
    if (k.tangential > 0) e += bond.state.shear_force.squaredNorm() / (2 * k.tangential);
    if (k.bending > 0) e += bond.state.bending_moment.squaredNorm() / (2 * k.bending);
    if (dim == 3 && k.twisting > 0)
      e += bond.state.twisting_moment * bond.state.twisting_moment / (2 * k.twisting);
  }
  return e;
}

template <int dim>
void CohesiveBonds<dim>::add_to_network(ContactNetwork<dim>& network) const {
  for (const auto& bond : bonds_) {
    if (bond.state.broken) continue;
    const Vec<dim>& n = bond.state.normal;
    network.add(bond.i, bond.j, bond.point, n, bond.branch,
                Vec<dim>(-bond.force.normal_force * n + bond.force.tangential_force),
                ContactKind::cohesive_bond);
  }
}

template <int dim>
std::vector<std::pair<std::string, double>> CohesiveBonds<dim>::figures() const {
  return {{"bonds", static_cast<double>(bonds_.size())},
          {"bonds_intact", static_cast<double>(intact())},
          {"bonds_broken", static_cast<double>(broken())},
          {"bond_energy", energy()}};
}

template <int dim>
std::vector<double> CohesiveBonds<dim>::state() const {
  std::vector<double> out;
  out.reserve(1 + bonds_.size() * values_per_bond<dim>);
  Writer w{out};
  w.put(static_cast<double>(bonds_.size()));
  for (const auto& b : bonds_) {
    w.put(b.i);
    w.put(b.j);
    w.put(b.state.rest_overlap);
    w.put<dim>(b.state.normal);
    w.put<dim>(b.state.shear_force);
    w.put<angular_dim<dim>>(b.state.bending_moment);
    w.put(b.state.twisting_moment);
    w.put(b.state.broken);
    w.put(b.force.normal_force);
    w.put<dim>(b.force.tangential_force);
    w.put<angular_dim<dim>>(b.force.moment);
    w.put(b.force.broke);
    w.put(b.overlap);
    w.put<dim>(b.point);
    w.put<dim>(b.branch);
  }
  return out;
}

template <int dim>
void CohesiveBonds<dim>::set_state(const std::vector<double>& state) {
  const std::size_t expected = 1 + bonds_.size() * values_per_bond<dim>;
  require_input(state.size() == expected && state[0] == static_cast<double>(bonds_.size()),
                "cohesive bonds restart: a state of " + std::to_string(state.size()) +
                    " values, expected " + std::to_string(expected) + " for " +
                    std::to_string(bonds_.size()) + " bonds");
  Reader r{state, 1};
  std::vector<Bond> bonds = bonds_;
  for (auto& b : bonds) {
    const double i = r.get(), j = r.get();
    require_input(i == b.i && j == b.j, "cohesive bonds restart: the state's bond (" + figure(i) +
                                            ", " + figure(j) + ") is not the scene's (" +
                                            std::to_string(b.i) + ", " + std::to_string(b.j) + ")");
    b.state.rest_overlap = r.get();
    r.get<dim>(b.state.normal);
    r.get<dim>(b.state.shear_force);
    r.get<angular_dim<dim>>(b.state.bending_moment);
    b.state.twisting_moment = r.get();
    b.state.broken = r.get() != 0;
    b.force.normal_force = r.get();
    r.get<dim>(b.force.tangential_force);
    r.get<angular_dim<dim>>(b.force.moment);
    b.force.broke = r.get() != 0;
    b.overlap = r.get();
    r.get<dim>(b.point);
    r.get<dim>(b.branch);
  }
  bonds_ = std::move(bonds);
  collect_intact();
}

template <int dim>
std::vector<std::pair<int, int>> CohesiveBonds<dim>::pairs_of_state(
    const std::vector<double>& state) {
  const std::size_t bonds = state.empty() ? 0 : static_cast<std::size_t>(state[0]);
  require_input(!state.empty() && state.size() == 1 + bonds * values_per_bond<dim>,
                "cohesive bonds restart: a state of " + std::to_string(state.size()) +
                    " values is not one of whole bonds");
  std::vector<std::pair<int, int>> pairs(bonds);
  for (std::size_t k = 0; k < bonds; ++k) {
    const std::size_t at = 1 + k * values_per_bond<dim>;
    pairs[k] = {static_cast<int>(state[at]), static_cast<int>(state[at + 1])};
  }
  return pairs;
}

template CohesiveBond bond_law<2>(const BondLaw&, double, double);
template CohesiveBond bond_law<3>(const BondLaw&, double, double);
template class CohesiveBonds<2>;
template class CohesiveBonds<3>;

}  // namespace forcechain::dem
