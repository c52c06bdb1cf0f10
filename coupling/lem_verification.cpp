#include "coupling/lem_verification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "core/random.h"
#include "coupling/lattice_calibration.h"
#include "coupling/lattice_comparison.h"
#include "lattice/lem_solver.h"
#include "mesh/lattice_builder.h"

namespace forcechain::coupling {

namespace {

using lattice::BoundaryCondition;
using lattice::LoadKind;

constexpr double youngs_modulus = 1e9;  // of the bonds [Pa]
constexpr double strain = 1e-4;
const double row_height = std::sqrt(3.0) / 2;  // a triangular lattice's rows per bond length

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

lattice::LemModel facet_springs(double alpha) {
  lattice::LemModel model;
  model.element = lattice::BondElement::facet_spring;
  model.shear_ratio = alpha;
  model.matrix.youngs_modulus = youngs_modulus;
  model.particle = model.interface = model.matrix;
  return model;
}

lattice::SolverParameters solver_parameters(double tolerance) {
  lattice::SolverParameters s;
  s.tolerance = tolerance;
  s.max_iterations = 5000;
  return s;
}

// The lattice of the unit-wide box [0, 1]^(dim−1) × [0, height] at bond length h (the last axis
// vertical; random: the rejection distance h over the dimension's ratio, as the lattice stage
// draws it).
template <int dim>
LatticeGeometry<dim> make_lattice(mesh::LatticeType type, mesh::LatticeShape shape, double h,
                                  double height, double radius, std::uint64_t seed) {
  Box<dim> box;
  box.min = Vec<dim>::Zero();
  box.max = Vec<dim>::Ones();
  box.max[dim - 1] = height;
  mesh::LatticeParameters p;
  p.type = type;
  p.spacing =
      type == mesh::LatticeType::random ? h / mesh::random_mean_bond_over_spacing_of<dim> : h;
  p.shape = shape;
  p.radius = radius;
  RandomStream random(seed, "lattice");
  return mesh::build_lattice<dim>(box, p, random, Reporter(true));
}

// One boundary value problem on both methods.
template <int dim>
struct HomogeneousProblem {
  std::vector<BoundaryCondition> lattice_conditions;
  FemProblem<dim> fem;  // mesh, loads; the material is set from the calibration
  double fem_cell_size = 0;
};

// The unit-wide box of the given height between bonded platens: bottom held, top moved down by
// ε·height, both without slip (every translation prescribed; rotations free).
template <int dim>
HomogeneousProblem<dim> bonded_platens(double height, double fem_h) {
  constexpr int vertical = dim - 1;
  HomogeneousProblem<dim> p;
  Vec<dim> down = Vec<dim>::Zero();
  down[vertical] = -strain * height;
  for (const char* platen : {"bottom", "top"})
    for (int c = 0; c < dim; ++c)
      p.lattice_conditions.push_back(
          {platen, c, LoadKind::displacement, std::string(platen) == "top" ? down[c] : 0.0});
  p.fem.mesh.box_max = Vec<3>::Ones();
  p.fem.mesh.box_max[vertical] = height;
  for (int d = 0; d < dim; ++d)
    p.fem.mesh.cells[std::size_t(d)] = int(std::lround((d == vertical ? height : 1) / fem_h));
  std::array<bool, dim> all;
  all.fill(true);
  p.fem.dirichlet = {{"bottom", all, [](const Vec<dim>&) { return Vec<dim>(Vec<dim>::Zero()); }},
                     {"top", all, [down](const Vec<dim>&) { return down; }}};
  p.fem_cell_size = fem_h;
  return p;
}

// The unit square with a hole of radius 0.2 at its centre, stretched along x by the faces'
// displacement (left held, right moved), the bottom-left corner held vertically.
HomogeneousProblem<2> plate_with_hole(double fem_h) {
  HomogeneousProblem<2> p;
  p.lattice_conditions = {{"left", 0, LoadKind::displacement, 0.0},
                          {"right", 0, LoadKind::displacement, strain},
                          {"corner", 1, LoadKind::displacement, 0.0}};
  p.fem.mesh.domain = FemDomainKind::plate_with_hole;
  p.fem.mesh.hole_radius = 0.2;
  p.fem.mesh.refinements = std::max(0, int(std::ceil(std::log2(0.25 / fem_h) - 1e-9)));
  p.fem.dirichlet = {{"left", {true, false}, [](const Vec<2>&) { return Vec<2>(0, 0); }},
                     {"right", {true, false}, [](const Vec<2>&) { return Vec<2>(strain, 0); }}};
  p.fem.point_constraints = {{Vec<2>(0, 0), 1, 0.0}};
  p.fem_cell_size = fem_h;
  return p;
}

// The disk of radius 0.5 in the unit square between flat rigid loads on its ±6° arcs, bonded:
// the bottom arc held, the top one moved down by ε·2R (free to slide, the disk would rock on
// the short arcs, a near-mechanism).
HomogeneousProblem<2> brazilian_disk(double fem_h, double load_arc) {
  HomogeneousProblem<2> p;
  p.lattice_conditions = {{"bottom", 0, LoadKind::displacement, 0.0},
                          {"bottom", 1, LoadKind::displacement, 0.0},
                          {"top", 0, LoadKind::displacement, 0.0},
                          {"top", 1, LoadKind::displacement, -strain}};
  p.fem.mesh.domain = FemDomainKind::disk;
  p.fem.mesh.center = Vec<3>(0.5, 0.5, 0);
  p.fem.mesh.radius = 0.5;
  p.fem.mesh.load_arc = load_arc;
  p.fem.mesh.refinements = std::max(0, int(std::ceil(std::log2(0.25 / fem_h) - 1e-9)));
  p.fem.dirichlet = {{"bottom", {true, true}, [](const Vec<2>&) { return Vec<2>(0, 0); }},
                     {"top", {true, true}, [](const Vec<2>&) { return Vec<2>(0, -strain); }}};
  p.fem_cell_size = fem_h;
  return p;
}

// The relative difference of σ_xx at the hole's top (Kirsch's concentration point) or σ_xx
// near the disk's centre against 2P/(π D t): each problem's second figure, from the lattice,
// its solution and the comparison (which holds the continuum at every node).
template <int dim>
using SecondFigure = std::function<double(const LatticeGeometry<dim>&, const LatticeSolution<dim>&,
                                          const LatticeContinuumComparison<dim>&)>;

double hole_top_stress(const LatticeGeometry<2>& lattice, const LatticeSolution<2>& lem,
                       const LatticeContinuumComparison<2>& comparison) {
  const Vec<2> top(0.5, 0.7);
  std::size_t nearest = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    if ((lattice.node_position[a] - top).norm() < (lattice.node_position[nearest] - top).norm())
      nearest = a;
  const double fem_xx = comparison.fem_stress[nearest](0, 0);
  return std::abs(lem.node_stress[nearest](0, 0) - fem_xx) / std::abs(fem_xx);
}

double disk_centre_stress(const LatticeGeometry<2>& lattice, const LatticeSolution<2>& lem,
                          const LatticeContinuumComparison<2>&) {
  double sum = 0, volume = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    if ((lattice.node_position[a] - Vec<2>(0.5, 0.5)).norm() < 0.05) {
      sum += lattice.node_volume[a] * lem.node_stress[a](0, 0);
      volume += lattice.node_volume[a];
    }
  const double P = std::abs(lem.reaction_force.at("top")[1]);
  const double closed_form = 2 * P / (M_PI * 1.0 * lattice.thickness);  // 2P/(π D t), D = 1
  return std::abs(sum / volume - closed_form) / closed_form;
}

// The half-angle of the arc a disk lattice is loaded on: its top set's rim nodes reach to the
// facet midway to the next rim node, not to the Load arc asked for (rim nodes lie about a bond
// apart, so the two differ by up to half a bond: the continuum is loaded on the lattice's arc).
double lattice_load_arc(const LatticeGeometry<2>& lattice) {
  const Vec<2> center = 0.5 * (lattice.box.min + lattice.box.max);
  double half_width = 0;
  for (const char* name : {"top", "bottom"}) {
    const auto& set = lattice.boundary_nodes.at(name);
    const bool upper = std::string(name) == "top";
    double inside = 0, outside = lattice.disk_radius;
    for (int n : lattice.boundary_nodes.at("rim")) {
      const Vec<2> d = lattice.node_position[std::size_t(n)] - center;
      if ((d[1] > 0) != upper) continue;
      if (std::find(set.begin(), set.end(), n) != set.end())
        inside = std::max(inside, std::abs(d[0]));
      else
        outside = std::min(outside, std::abs(d[0]));
    }
    half_width += 0.25 * (inside + outside);  // the mean of both arcs' midpoints
  }
  return std::asin(std::min(1.0, half_width / lattice.disk_radius));
}

template <int dim>
struct SeriesSpec {
  std::string name, description;
  mesh::LatticeType type;
  mesh::LatticeShape shape;
  double height, radius, alpha;
  std::vector<double> spacings;
  HomogeneousProblem<dim> problem;
  std::string second_error;
  SecondFigure<dim> second;  // empty: the mean-stress difference
  std::string criterion;
  RateCriterion rate;
  int realizations = 1;  // random lattices: rows are means over this many seeds
  // A support at one node: compare the displacements but for a rigid translation.
  bool modulo_translation = false;
};

template <int dim>
VerificationCase homogeneous_series(const SeriesSpec<dim>& spec, MPI_Comm comm,
                                    const std::function<void(const VerificationRow&)>& report) {
  VerificationCase c;
  c.name = spec.name;
  c.description = spec.description;
  c.parameter = "bond_length";
  c.error = std::string("relative L2 difference of the node displacements, LEM against FEM") +
            (spec.modulo_translation ? ", but for a rigid translation (the vertical support "
                                       "is one node)"
                                     : "");
  c.second_error = spec.second_error;
  c.criterion = spec.criterion;
  c.rate = spec.rate;
  if (spec.realizations > 1)
    c.description +=
        "; each row the mean over " + std::to_string(spec.realizations) + " lattices (seeds)";
  const auto model = facet_springs(spec.alpha);
  for (double h : spec.spacings) {
    VerificationRow row;
    row.parameter = row.cell_size = h;
    // A random lattice's figures scatter from one realization to the next: the row is the
    // mean over several seeds (its time and size those of one).
    for (int k = 0; k < spec.realizations; ++k) {
      Timings timings;
      const auto start = std::chrono::steady_clock::now();
      const auto lattice = make_lattice<dim>(spec.type, spec.shape, h, spec.height, spec.radius,
                                             7 + std::uint64_t(k));
      const auto lem = lattice::solve_lem(lattice, model, spec.problem.lattice_conditions,
                                          solver_parameters(1e-12), comm, timings, Reporter(true));
      row.seconds += seconds_since(start) / spec.realizations;
      const auto calibration = calibrate_lattice(lattice, model, solver_parameters(1e-12), comm,
                                                 timings, Reporter(true), strain);
      FemProblem<dim> fem_problem = spec.problem.fem;
      if constexpr (dim == 2)
        if (spec.shape == mesh::LatticeShape::disk)
          fem_problem.mesh.load_arc = lattice_load_arc(lattice);
      fem_problem.mesh.degree = 2;
      fem_problem.material = {calibration.youngs_modulus, calibration.poisson_ratio};
      fem_problem.plane = PlaneModel::stress;
      fem_problem.solver.tolerance = 1e-12;
      FemElasticity<dim> fem(fem_problem, comm);
      fem.run(timings);
      const auto diff =
          compare_lattice_with_continuum(lattice, lem, fem, spec.problem.fem_cell_size);
      row.dofs = static_cast<long long>(lattice::dofs_per_node<dim> * lattice.nodes());
      row.iterations = lem.iterations;
      row.error +=
          (spec.modulo_translation ? diff.displacement_modulo_translation : diff.displacement) /
          spec.realizations;
      row.stress_error +=
          (spec.second ? spec.second(lattice, lem, diff) : diff.mean_stress) / spec.realizations;
    }
    c.rows.push_back(row);
    report(row);
  }
  finish_case(c);
  return c;
}

}  // namespace

std::vector<VerificationCase> lem_verification_cases(
    bool quick, MPI_Comm comm, const std::function<void(const std::string&)>& progress) {
  std::vector<VerificationCase> cases;
  const auto reporter = [&](const std::string& name, const std::string& parameter) {
    return [&progress, name, parameter](const VerificationRow& r) {
      std::ostringstream line;
      line << name << ": " << parameter << " " << r.parameter << ", " << r.dofs << " DOF, error "
           << r.error << ", second " << r.stress_error << ", " << r.seconds << " s";
      progress(line.str());
    };
  };

  // Patch test: facet springs with α = 1 on a random lattice, u = ε x and θ = 0 on the contour
  // (a uniform strain is then an exact equilibrium, physics.md §2): every node stress is the
  // applied σ = E ε (ν = 0), to the solver tolerance.
  {
    VerificationCase c;
    c.name = "lem-patch-random";
    c.description = "patch test, facet springs α = 1 on a random lattice (bond length " +
                    std::string(quick ? "0.02" : "0.01") +
                    "), contour u = εx with ε_xx = ε, ε_yy = −ε/2, ε_xy = ε/3, over the CG "
                    "tolerance";
    c.parameter = "tolerance";
    c.error = "max over the interior nodes of ‖σ^a − Eε‖/‖Eε‖";
    c.second_error = "max over nodes of |u^a − εx^a| / max |εx|";
    c.criterion =
        "the uniform strain is the lattice's exact solution, so every row's stress error is the "
        "solver's: at most 10³ times the CG tolerance (the relative residual bounds the relative "
        "error up to the system's conditioning; a node stress averages its bonds' forces)";
    const auto lattice = make_lattice<2>(mesh::LatticeType::random, mesh::LatticeShape::box,
                                         quick ? 0.02 : 0.01, 1.0, 0, 3);
    Mat<2> eps;
    eps << strain, strain / 3, strain / 3, -strain / 2;
    std::vector<BoundaryCondition> conditions;
    for (const char* set : {"bottom", "top", "left", "right"}) {
      for (int i = 0; i < 2; ++i)
        conditions.push_back({set, i, LoadKind::displacement, 0.0, {eps(i, 0), eps(i, 1)}});
      conditions.push_back({set, 2, LoadKind::displacement, 0.0});
    }
    const Mat<2> sigma = youngs_modulus * eps;
    std::vector<char> on_contour(lattice.nodes(), 0);
    for (const char* set : {"bottom", "top", "left", "right"})
      for (int a : lattice.boundary_nodes.at(set)) on_contour[std::size_t(a)] = 1;
    const auto report = reporter(c.name, c.parameter);
    for (double tolerance : quick ? std::vector<double>{1e-4, 1e-8, 1e-12}
                                  : std::vector<double>{1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
      Timings timings;
      const auto start = std::chrono::steady_clock::now();
      // From zero: the affine start is this patch's exact solution, and the case measures
      // how the error follows the solver's tolerance.
      auto parameters = solver_parameters(tolerance);
      parameters.initial_guess = "zero";
      const auto s = lattice::solve_lem(lattice, facet_springs(1.0), conditions, parameters, comm,
                                        timings, Reporter(true));
      VerificationRow row;
      row.seconds = seconds_since(start);
      row.parameter = tolerance;
      row.error_bound = 1e3 * tolerance;
      row.dofs = static_cast<long long>(3 * lattice.nodes());
      row.iterations = s.iterations;
      double u_scale = 0;
      for (const auto& x : lattice.node_position) u_scale = std::max(u_scale, (eps * x).norm());
      for (std::size_t a = 0; a < lattice.nodes(); ++a) {
        // A contour node's stress lacks its reaction (σ^a sums its bonds only): interior ones.
        if (!on_contour[a])
          row.error = std::max(row.error, (s.node_stress[a] - sigma).norm() / sigma.norm());
        row.stress_error =
            std::max(row.stress_error,
                     (s.displacement[a] - eps * lattice.node_position[a]).norm() / u_scale);
      }
      c.rows.push_back(row);
      report(row);
    }
    finish_case(c);
    cases.push_back(c);
  }

  // The regular triangular lattice's moduli (facet springs, α = 1/3: E = 2E(1+α)/(3+α) = 0.8E,
  // ν = (1−α)/(3+α) = 0.2, physics.md §2) from the calibration's patch tests on samples of
  // L/h = 10 … : the contour's missing bonds make a surface effect of order h/L.
  {
    VerificationCase c;
    c.name = "lem-moduli-triangular";
    c.description =
        "calibrated E of the regular triangular lattice (facet springs, α = 1/3) on "
        "a 1 × √3/2 sample over the bond length, against 2E(1+α)/(3+α)";
    c.parameter = "bond_length";
    c.error = "|E_calibrated − E_exact| / E_exact";
    c.second_error = "|ν_calibrated − 0.2|";
    c.expected_rate = 1;
    c.rate = {0.7, 1.3};
    c.criterion =
        "observed rate (last two rows) within 0.3 of 1: the sample's contour lacks the bonds of "
        "the infinite lattice, a surface layer of one bond whose share of the sample is h/L";
    const auto report = reporter(c.name, c.parameter);
    const double alpha = 1.0 / 3.0, exact_e = 2 * youngs_modulus * (1 + alpha) / (3 + alpha);
    for (double h : quick ? std::vector<double>{0.1, 0.05, 0.025}
                          : std::vector<double>{0.1, 0.05, 0.025, 0.0125, 0.00625}) {
      Timings timings;
      const auto start = std::chrono::steady_clock::now();
      const auto lattice = make_lattice<2>(mesh::LatticeType::triangular, mesh::LatticeShape::box,
                                           h, row_height, 0, 1);
      const auto cal = calibrate_lattice(lattice, facet_springs(alpha), solver_parameters(1e-12),
                                         comm, timings, Reporter(true), strain);
      VerificationRow row;
      row.seconds = seconds_since(start);
      row.parameter = row.cell_size = h;
      row.dofs = static_cast<long long>(3 * lattice.nodes());
      row.iterations = cal.iterations;
      row.error = std::abs(cal.youngs_modulus - exact_e) / exact_e;
      row.stress_error = std::abs(cal.poisson_ratio - 0.2);
      c.rows.push_back(row);
      report(row);
    }
    finish_case(c);
    cases.push_back(c);
  }

  // The homogeneous limit: the same boundary value problem on the lattice and on the continuum
  // (Q2, plane stress) with the moduli the calibration measures on that lattice.
  const double alpha = 1.0 / 3.0;
  std::vector<SeriesSpec<2>> series;
  series.push_back({"lem-vs-fem-bonded-platens",
                    "compression between bonded platens (ε = 1e-4) of a 1 × √3/2 sample, "
                    "regular triangular lattice of facet springs (α = 1/3), against Q2",
                    mesh::LatticeType::triangular,
                    mesh::LatticeShape::box,
                    row_height,
                    0,
                    alpha,
                    quick ? std::vector<double>{0.1, 0.05, 0.025}
                          : std::vector<double>{0.1, 0.05, 0.025, 0.0125, 0.00625},
                    bonded_platens<2>(row_height, quick ? 0.01 : 0.005),
                    "‖σ̄_LEM − σ̄_FEM‖/‖σ̄_FEM‖ (the effective-modulus difference)",
                    {},
                    "observed rate of ‖Δu‖ (last two rows) in [1, 2]: between the contour's "
                    "surface layer (order 1) and the regular lattice's interior consistency "
                    "(order 2)",
                    {1, 2},
                    1});
  if (!quick) {
    const std::string random_criterion =
        "least-squares rate of the seed-averaged ‖Δu‖ at least 0.6: first order is expected "
        "(the contour's surface layer and the disorder of the points are both of one bond "
        "length); the band's lower end allows the scatter of three realizations per spacing";
    series.push_back({"lem-vs-fem-bonded-platens-random",
                      "the bonded platens on a random lattice (facet springs, α = 1/3)",
                      mesh::LatticeType::random,
                      mesh::LatticeShape::box,
                      row_height,
                      0,
                      alpha,
                      {0.05, 0.025, 0.0125, 0.00625},
                      bonded_platens<2>(row_height, 0.005),
                      "‖σ̄_LEM − σ̄_FEM‖/‖σ̄_FEM‖ (the effective-modulus difference)",
                      {},
                      random_criterion,
                      {0.6, 0, true},
                      3});
    series.push_back({"lem-vs-fem-plate-with-hole",
                      "the unit plate with a hole (R = 0.2) stretched by ε = 1e-4 between its "
                      "faces, random lattice (facet springs, α = 1/3), against Q2",
                      mesh::LatticeType::random,
                      mesh::LatticeShape::plate_with_hole,
                      1.0,
                      0.2,
                      alpha,
                      {0.05, 0.025, 0.0125, 0.00625},
                      plate_with_hole(0.005),
                      "|σ_xx LEM − FEM| / |σ_xx FEM| at the hole's top (Kirsch's point)",
                      hole_top_stress,
                      random_criterion,
                      {0.6, 0, true},
                      3});
    series.push_back({"lem-vs-fem-brazilian",
                      "the Brazilian disk (R = 0.5) between bonded flat loads on ±6° arcs, random "
                      "lattice (facet springs, α = 1/3), against Q2 (h = 0.0025) loaded on the "
                      "lattice's arc",
                      mesh::LatticeType::random,
                      mesh::LatticeShape::disk,
                      1.0,
                      0.5,
                      alpha,
                      {0.05, 0.025, 0.0125, 0.00625},
                      // The continuum's load arc ends at one of its boundary faces, so it
                      // is resolved to half a face: 0.0025 keeps that below the finest
                      // lattices' difference.
                      brazilian_disk(0.0025, 6 * M_PI / 180),
                      "|σ_xx − 2P/(πDt)| / (2P/(πDt)) over the LEM nodes within R/10 of the "
                      "centre, P the LEM's load",
                      disk_centre_stress,
                      random_criterion,
                      {0.6, 0, true},
                      3});
  }
  for (auto& spec : series) {
    spec.modulo_translation = spec.shape == mesh::LatticeShape::plate_with_hole;
    cases.push_back(homogeneous_series(spec, comm, reporter(spec.name, "bond_length")));
  }

  // The homogeneous limit in 3D: the unit cube between bonded platens, a random lattice (the
  // regular FCC one has its closed forms in the calibration's tests) against Q2 hexahedra on
  // 10³ cells (8³ in the quick suite), whose own error is far below the lattices' differences:
  // halving the cells moves ‖Δu‖ of the finest lattice by 0.2 % and ‖Δσ̄‖ by 0.7 %, 8³ instead of
  // 10³ moves them by 0.1 % and 0.2 %. One lattice per spacing: a 3D row averages over more nodes
  // per L/h than a 2D one (three seeds scatter by 6 % at h = 0.2, 1 % at 0.1).
  const double fem_h = quick ? 0.125 : 0.1;
  cases.push_back(homogeneous_series(
      SeriesSpec<3>{"lem-vs-fem-3d-bonded-platens",
                    "compression between bonded platens (ε = 1e-4) of the unit cube, random 3D "
                    "lattice of facet springs (α = 1/3), against Q2 hexahedra (h = " +
                        figure(fem_h, 3) + ")",
                    mesh::LatticeType::random,
                    mesh::LatticeShape::box,
                    1.0,
                    0,
                    alpha,
                    quick ? std::vector<double>{0.2, 0.14, 0.1}
                          : std::vector<double>{0.2, 0.14, 0.1, 0.07, 0.05},
                    bonded_platens<3>(1.0, fem_h),
                    "‖σ̄_LEM − σ̄_FEM‖/‖σ̄_FEM‖ (the effective-modulus difference)",
                    {},
                    "least-squares rate of ‖Δu‖ at least 0.6, as the 2D random lattices: first "
                    "order is expected (the contour's surface layer and the disorder of the points "
                    "are both of one bond length); the band's lower end allows the scatter of one "
                    "lattice per spacing",
                    {0.6, 0, true},
                    1},
      comm, reporter("lem-vs-fem-3d-bonded-platens", "bond_length")));
  return cases;
}

}  // namespace forcechain::coupling
