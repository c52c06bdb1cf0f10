// deal.II linear elasticity (fem_elasticity.h): the tutorials' driver class (step-8 for the
// bilinear form, step-17/18 for the shared triangulation and distributed matrices, step-40's
// Trilinos linear algebra).
#include "coupling/fem_elasticity.h"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "core/errors.h"

namespace forcechain::coupling {

namespace dl = dealii;

namespace {

// λ and μ of the material; plane stress (2D) through λ* = 2λμ/(λ + 2μ).
template <int dim>
std::pair<double, double> lame_constants(const FemMaterial& m, PlaneModel plane) {
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  const double mu = E / (2 * (1 + nu));
  double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  if (dim == 2 && plane == PlaneModel::stress) lambda = 2 * lambda * mu / (lambda + 2 * mu);
  return {lambda, mu};
}

}  // namespace

template <int dim>
Mat<dim> isotropic_stress(const Mat<dim>& strain, const FemMaterial& m, PlaneModel plane) {
  const auto [lambda, mu] = lame_constants<dim>(m, plane);
  return lambda * strain.trace() * Mat<dim>::Identity() + 2 * mu * strain;
}

namespace {

template <int dim>
dl::Point<dim> to_point(const Vec<dim>& x) {
  dl::Point<dim> p;
  for (int d = 0; d < dim; ++d) p[d] = x[d];
  return p;
}

template <int dim>
Vec<dim> to_vec(const dl::Point<dim>& p) {
  Vec<dim> x;
  for (int d = 0; d < dim; ++d) x[d] = p[d];
  return x;
}

/// A VectorField as a deal.II Function with dim components.
template <int dim>
class FieldFunction : public dl::Function<dim> {
 public:
  explicit FieldFunction(VectorField<dim> field)
      : dl::Function<dim>(dim), field_(std::move(field)) {}
  double value(const dl::Point<dim>& p, const unsigned int component) const override {
    return field_(to_vec(p))[component];
  }
  void vector_value(const dl::Point<dim>& p, dl::Vector<double>& values) const override {
    const Vec<dim> v = field_(to_vec(p));
    for (int d = 0; d < dim; ++d) values[d] = v[d];
  }

 private:
  VectorField<dim> field_;
};

// Boundary ids as the generators colourise them (x−, x+, y−, y+, z− and z+ 0…5; the plate's hole 4;
// the disk's rim 0).
std::map<std::string, dl::types::boundary_id> boundary_ids(const FemMesh& mesh, int dim) {
  switch (mesh.domain) {
    case FemDomainKind::box:
      if (dim == 2) return {{"left", 0}, {"right", 1}, {"bottom", 2}, {"top", 3}};
      // The last axis is vertical: bottom and top are the z faces in 3D (as the lattice's).
      return {{"left", 0}, {"right", 1}, {"front", 2}, {"back", 3}, {"bottom", 4}, {"top", 5}};
    case FemDomainKind::plate_with_hole:
      return {{"left", 0}, {"right", 1}, {"bottom", 2}, {"top", 3}, {"hole", 4}};
    case FemDomainKind::disk:
      if (mesh.load_arc > 0) return {{"boundary", 0}, {"rim", 0}, {"top", 1}, {"bottom", 2}};
      return {{"boundary", 0}, {"rim", 0}};
    case FemDomainKind::given:
      return {{"left", 0}, {"right", 1}, {"bottom", 2}, {"top", 3}, {"surface", 6}};
  }
  return {};
}

}  // namespace

template <int dim>
struct FemElasticity<dim>::Impl {
  Impl(const FemProblem<dim>& p, MPI_Comm c)
      : problem(p),
        comm(c),
        triangulation(c, dl::Triangulation<dim>::none, false,
                      dl::parallel::shared::Triangulation<dim>::partition_metis),
        dof_handler(triangulation) {}

  void setup();
  void assemble();
  void solve();
  void make_mesh();
  dl::types::boundary_id boundary_id(const std::string& name) const;
  const FemMaterial& material_of(dl::types::material_id id) const {
    return problem.materials.empty() ? problem.material : problem.materials.at(int(id));
  }
  Mat<dim> stress_of(const dl::Tensor<2, dim>& gradient, dl::types::material_id id) const;
  void make_given_mesh();
  template <typename Evaluate>
  std::vector<double> values_in_cells(const std::vector<Vec<dim>>& points, int components,
                                      Evaluate&& evaluate) const;
  std::vector<Vec<dim>> displacement_in_cells(const std::vector<Vec<dim>>& points) const;
  std::vector<Mat<dim>> stress_in_cells(const std::vector<Vec<dim>>& points) const;
  /// Gauss points of degree + 3 per direction for the error norms (9.4's simplex rules stop
  /// at 4).
  std::unique_ptr<dl::Quadrature<dim>> error_quadrature() const {
    const unsigned int order = static_cast<unsigned int>(problem.mesh.degree) + 3;
    if (problem.mesh.shape == FemCellShape::simplex)
      return std::make_unique<dl::QGaussSimplex<dim>>(std::min(order, 4u));
    return std::make_unique<dl::QGauss<dim>>(order);
  }

  FemProblem<dim> problem;
  MPI_Comm comm;
  dl::parallel::shared::Triangulation<dim> triangulation;
  std::unique_ptr<dl::FiniteElement<dim>> fe;
  std::unique_ptr<dl::Mapping<dim>> mapping;
  std::unique_ptr<dl::Quadrature<dim>> quadrature;
  std::unique_ptr<dl::Quadrature<dim - 1>> face_quadrature;
  dl::DoFHandler<dim> dof_handler;
  dl::IndexSet locally_owned, locally_relevant;
  dl::AffineConstraints<double> constraints;
  dl::TrilinosWrappers::SparseMatrix system_matrix;
  dl::TrilinosWrappers::MPI::Vector solution, system_rhs;
  dl::TrilinosWrappers::MPI::Vector ghosted;  // the solution with ghosts, after solve()
  std::map<std::string, dl::types::boundary_id> ids;
  FemReport report;
  mutable dl::Utilities::MPI::RemotePointEvaluation<dim> points_cache;
  // The cells holding the points of the last composite evaluation, and the points: the
  // lattice comparison asks for displacements and stresses at the same points, located once.
  mutable std::vector<Vec<dim>> located_points;
  mutable std::vector<
      std::pair<typename dl::Triangulation<dim>::active_cell_iterator, dl::Point<dim>>>
      located;
};

template <int dim>
dl::types::boundary_id FemElasticity<dim>::Impl::boundary_id(const std::string& name) const {
  const auto it = ids.find(name);
  if (it == ids.end()) {
    std::string known;
    for (const auto& [n, id] : ids) known += (known.empty() ? "" : ", ") + n;
    throw InputError("fem: boundary \"" + name + "\" does not exist on this domain (expected " +
                     known + ")");
  }
  return it->second;
}

template <int dim>
Mat<dim> FemElasticity<dim>::Impl::stress_of(const dl::Tensor<2, dim>& gradient,
                                             dl::types::material_id id) const {
  Mat<dim> strain;
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b) strain(a, b) = 0.5 * (gradient[a][b] + gradient[b][a]);
  return isotropic_stress<dim>(strain, material_of(id), problem.plane);
}

template <int dim>
void FemElasticity<dim>::Impl::make_given_mesh() {
  const FemMesh& m = problem.mesh;
  std::vector<dl::Point<dim>> vertices(m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (int d = 0; d < dim; ++d) vertices[v][d] = m.vertices[v][d];
  std::vector<dl::CellData<dim>> cells;
  cells.reserve(m.cells_of_mesh.size());
  for (std::size_t c = 0; c < m.cells_of_mesh.size(); ++c) {
    dl::CellData<dim> cell(dim + 1);
    for (int k = 0; k <= dim; ++k)
      cell.vertices[k] = static_cast<unsigned int>(m.cells_of_mesh[c][k]);
    cell.material_id = static_cast<dl::types::material_id>(m.cell_material[c]);
    cells.push_back(cell);
  }
  triangulation.create_triangulation(vertices, cells, dl::SubCellData());
  // Faces on the box get its faces' ids (as the box generator colourises them), the pores'
  // faces "surface".
  const double tolerance = 1e-9 * (m.box_max - m.box_min).norm();
  for (const auto& cell : triangulation.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      face->set_boundary_id(6);
      const dl::Point<dim> c = face->center();
      for (int d = 0; d < dim; ++d) {
        if (std::abs(c[d] - m.box_min[d]) < tolerance) face->set_boundary_id(2 * d);
        if (std::abs(c[d] - m.box_max[d]) < tolerance) face->set_boundary_id(2 * d + 1);
      }
    }
}

template <int dim>
void FemElasticity<dim>::Impl::make_mesh() {
  const FemMesh& m = problem.mesh;
  const bool simplex = m.shape == FemCellShape::simplex;
  dl::Point<dim> p1, p2;
  for (int d = 0; d < dim; ++d) {
    p1[d] = m.box_min[d];
    p2[d] = m.box_max[d];
  }
  if (m.domain == FemDomainKind::given) {
    make_given_mesh();
  } else if (m.domain == FemDomainKind::box) {
    std::vector<unsigned int> cells(dim);
    for (int d = 0; d < dim; ++d) cells[d] = static_cast<unsigned int>(m.cells[d]);
    if (simplex) {
      // deal.II 9.4 does not colourise this mesh: the faces' ids from where they lie.
      dl::GridGenerator::subdivided_hyper_rectangle_with_simplices(triangulation, cells, p1, p2);
      const double tolerance = 1e-9 * (p2 - p1).norm();
      for (const auto& cell : triangulation.active_cell_iterators())
        for (const auto& face : cell->face_iterators()) {
          if (!face->at_boundary()) continue;
          const dl::Point<dim> c = face->center();
          for (int d = 0; d < dim; ++d) {
            if (std::abs(c[d] - p1[d]) < tolerance) face->set_boundary_id(2 * d);
            if (std::abs(c[d] - p2[d]) < tolerance) face->set_boundary_id(2 * d + 1);
          }
        }
    } else {
      dl::GridGenerator::subdivided_hyper_rectangle(triangulation, cells, p1, p2, true);
    }
  } else {
    // Quadrilaterals generated in place (the generators attach manifolds that refer to the
    // triangulation they fill); simplices by splitting them, with the circle's manifold put
    // back on the curved boundary (the split keeps the boundary ids only).
    const bool plate = m.domain == FemDomainKind::plate_with_hole;
    dl::Point<dim> center;
    for (int d = 0; d < dim; ++d) center[d] = plate ? 0.5 * (p1[d] + p2[d]) : m.center[d];
    const auto generate = [&](dl::Triangulation<dim>& into) {
      if (plate) {
        const double half_x = 0.5 * (p2[0] - p1[0]), half_y = 0.5 * (p2[1] - p1[1]);
        const double inner = std::min(half_x, half_y);
        dl::GridGenerator::plate_with_a_hole(into, m.hole_radius, inner, half_y - inner,
                                             half_y - inner, half_x - inner, half_x - inner, center,
                                             0, 1, 1., 2, true);
      } else {
        dl::GridGenerator::hyper_ball_balanced(into, center, m.radius);
      }
    };
    if (!simplex) {
      generate(triangulation);
    } else {
      dl::Triangulation<dim> quads;
      generate(quads);
      dl::GridGenerator::convert_hypercube_to_simplex_mesh(quads, triangulation);
      const dl::types::boundary_id curved = plate ? 4 : 0;
      triangulation.set_all_manifold_ids(dl::numbers::flat_manifold_id);
      for (const auto& cell : triangulation.active_cell_iterators())
        for (const auto& face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == curved) face->set_manifold_id(0);
      triangulation.set_manifold(0, dl::SphericalManifold<dim>(center));
    }
  }
  triangulation.refine_global(static_cast<unsigned int>(m.refinements));
  if (m.domain == FemDomainKind::disk && m.load_arc > 0) {
    const double half_width = m.radius * std::sin(m.load_arc) * (1 + 1e-12);
    for (const auto& cell : triangulation.active_cell_iterators())
      for (const auto& face : cell->face_iterators())
        if (face->at_boundary() && std::abs(face->center()[0] - m.center[0]) <= half_width)
          face->set_boundary_id(face->center()[1] > m.center[1] ? 1 : 2);
  }
}

template <int dim>
void FemElasticity<dim>::Impl::setup() {
  located_points.clear();  // a new mesh: no cell located yet
  located.clear();
  const FemMesh& m = problem.mesh;
  ids = boundary_ids(m, dim);
  make_mesh();
  const bool simplex = m.shape == FemCellShape::simplex;
  const unsigned int k = static_cast<unsigned int>(m.degree);
  if (simplex) {
    fe = std::make_unique<dl::FESystem<dim>>(dl::FE_SimplexP<dim>(k), dim);
    mapping = std::make_unique<dl::MappingFE<dim>>(dl::FE_SimplexP<dim>(k));
    quadrature = std::make_unique<dl::QGaussSimplex<dim>>(k + 1);
    if constexpr (dim == 2)
      face_quadrature = std::make_unique<dl::QGauss<dim - 1>>(k + 1);
    else
      face_quadrature = std::make_unique<dl::QGaussSimplex<dim - 1>>(k + 1);
  } else {
    fe = std::make_unique<dl::FESystem<dim>>(dl::FE_Q<dim>(k), dim);
    mapping = std::make_unique<dl::MappingQ<dim>>(k);
    quadrature = std::make_unique<dl::QGauss<dim>>(k + 1);
    face_quadrature = std::make_unique<dl::QGauss<dim - 1>>(k + 1);
  }
  dof_handler.distribute_dofs(*fe);
  dl::DoFRenumbering::subdomain_wise(dof_handler);  // each rank's DoFs contiguous
  locally_owned = dof_handler.locally_owned_dofs();
  dl::DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant);

  constraints.clear();
  constraints.reinit(locally_relevant);
  for (const FemDirichlet<dim>& bc : problem.dirichlet) {
    std::vector<bool> mask(dim);
    for (int d = 0; d < dim; ++d) mask[d] = bc.components[d];
    dl::VectorTools::interpolate_boundary_values(*mapping, dof_handler, boundary_id(bc.boundary),
                                                 FieldFunction<dim>(bc.displacement), constraints,
                                                 dl::ComponentMask(mask));
  }
  // Point constraints: the vertex nearest to the point (the same on every rank: each holds
  // the whole mesh).
  for (const FemPointConstraint<dim>& pc : problem.point_constraints) {
    double best = std::numeric_limits<double>::max();
    dl::types::global_dof_index dof = dl::numbers::invalid_dof_index;
    for (const auto& cell : dof_handler.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices()) {
        const double distance = (to_vec<dim>(cell->vertex(v)) - pc.point).norm();
        if (distance < best) {
          best = distance;
          dof = cell->vertex_dof_index(v, static_cast<unsigned int>(pc.component));
        }
      }
    if (locally_relevant.is_element(dof) && !constraints.is_constrained(dof)) {
      constraints.add_line(dof);
      constraints.set_inhomogeneity(dof, pc.value);
    }
  }
  constraints.close();

  dl::DynamicSparsityPattern dsp(locally_relevant);
  dl::DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  dl::SparsityTools::distribute_sparsity_pattern(dsp, locally_owned, comm, locally_relevant);
  system_matrix.reinit(locally_owned, locally_owned, dsp, comm);
  solution.reinit(locally_owned, comm);
  system_rhs.reinit(locally_owned, comm);
  report.dofs = static_cast<long long>(dof_handler.n_dofs());
  report.cells = static_cast<long long>(triangulation.n_global_active_cells());
}

template <int dim>
void FemElasticity<dim>::Impl::assemble() {
  const dl::FEValuesExtractors::Vector displacement(0);
  dl::FEValues<dim> fe_values(*mapping, *fe, *quadrature,
                              dl::update_values | dl::update_gradients |
                                  dl::update_quadrature_points | dl::update_JxW_values);
  dl::FEFaceValues<dim> face_values(
      *mapping, *fe, *face_quadrature,
      dl::update_values | dl::update_quadrature_points | dl::update_JxW_values);
  const unsigned int n = fe->n_dofs_per_cell();
  dl::FullMatrix<double> cell_matrix(n, n);
  dl::Vector<double> cell_rhs(n);
  std::vector<dl::types::global_dof_index> dofs(n);
  std::map<dl::types::boundary_id, const VectorField<dim>*> tractions;
  for (const FemTraction<dim>& t : problem.traction)
    tractions[boundary_id(t.boundary)] = &t.traction;

  std::vector<dl::SymmetricTensor<2, dim>> strain(n);
  std::vector<double> divergence(n);
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    cell_matrix = 0;
    cell_rhs = 0;
    // σ(ε) = λ tr(ε) I + 2 μ ε (λ* in plane stress): ε(φ_i) : σ(ε(φ_j)).
    const auto [lambda, mu] = lame_constants<dim>(material_of(cell->material_id()), problem.plane);
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      const double JxW = fe_values.JxW(q);
      for (unsigned int i = 0; i < n; ++i) {
        strain[i] = fe_values[displacement].symmetric_gradient(i, q);
        divergence[i] = fe_values[displacement].divergence(i, q);
      }
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j <= i; ++j)
          cell_matrix(i, j) +=
              (lambda * divergence[i] * divergence[j] + 2 * mu * (strain[i] * strain[j])) * JxW;
      if (problem.body_force) {
        const Vec<dim> b = problem.body_force(to_vec<dim>(fe_values.quadrature_point(q)));
        dl::Tensor<1, dim> force;
        for (int d = 0; d < dim; ++d) force[d] = b[d];
        for (unsigned int i = 0; i < n; ++i)
          cell_rhs(i) += fe_values[displacement].value(i, q) * force * JxW;
      }
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i + 1; j < n; ++j) cell_matrix(i, j) = cell_matrix(j, i);
    if (!tractions.empty())
      for (const auto& face : cell->face_iterators()) {
        if (!face->at_boundary()) continue;
        const auto it = tractions.find(face->boundary_id());
        if (it == tractions.end()) continue;
        face_values.reinit(cell, face);
        for (const unsigned int q : face_values.quadrature_point_indices()) {
          const Vec<dim> t = (*it->second)(to_vec<dim>(face_values.quadrature_point(q)));
          dl::Tensor<1, dim> traction;
          for (int d = 0; d < dim; ++d) traction[d] = t[d];
          for (unsigned int i = 0; i < n; ++i)
            cell_rhs(i) += face_values[displacement].value(i, q) * traction * face_values.JxW(q);
        }
      }
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix, system_rhs);
  }
  system_matrix.compress(dl::VectorOperation::add);
  system_rhs.compress(dl::VectorOperation::add);
}

template <int dim>
void FemElasticity<dim>::Impl::solve() {
  const FemSolverParameters& s = problem.solver;
  const double rhs_norm = system_rhs.l2_norm();
  std::ostringstream description;
  if (s.solver == "direct") {
    dl::SolverControl control(1, 0);
    dl::TrilinosWrappers::SolverDirect direct(control);
    direct.solve(system_matrix, solution, system_rhs);
    report.iterations = 1;
    description << "Amesos KLU (direct)";
  } else {
    // ML smoothed aggregation with the translations as near nullspace (the rotations are not
    // passed: deal.II 9.4's wrapper takes constant modes only).
    dl::TrilinosWrappers::PreconditionAMG amg;
    dl::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.higher_order_elements = problem.mesh.degree > 1;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = 0.02;
    dl::DoFTools::extract_constant_modes(dof_handler, dl::ComponentMask(dim, true),
                                         data.constant_modes);
    amg.initialize(system_matrix, data);
    dl::SolverControl control(static_cast<unsigned int>(s.max_iterations),
                              s.tolerance * (rhs_norm > 0 ? rhs_norm : 1), false, false);
    dl::SolverCG<dl::TrilinosWrappers::MPI::Vector> cg(control);
    try {
      cg.solve(system_matrix, solution, system_rhs, amg);
    } catch (const dl::SolverControl::NoConvergence& e) {
      std::ostringstream out;
      out << "fem: CG + ML AMG did not converge: relative residual "
          << e.last_residual / (rhs_norm > 0 ? rhs_norm : 1) << " after " << e.last_step
          << " iterations (tolerance " << s.tolerance << ", " << report.dofs << " DOF)";
      throw FemSolveFailure(out.str());
    }
    report.iterations = static_cast<int>(control.last_step());
    description << "CG + ML smoothed aggregation (translations as near nullspace, Chebyshev "
                   "smoother, 2 sweeps)";
  }
  // The true residual of the condensed system, whatever the solver said (before the
  // constrained entries are set to their values: the condensed rows do not hold them).
  dl::TrilinosWrappers::MPI::Vector residual(locally_owned, comm);
  system_matrix.vmult(residual, solution);
  residual -= system_rhs;
  report.relative_residual = residual.l2_norm() / (rhs_norm > 0 ? rhs_norm : 1);
  constraints.distribute(solution);
  report.converged = report.relative_residual <= 10 * s.tolerance;
  report.solver_description = description.str();
  if (!report.converged) {
    std::ostringstream out;
    out << "fem: " << description.str() << " left a relative residual " << report.relative_residual
        << " (tolerance " << s.tolerance << ", " << report.dofs << " DOF)";
    throw FemSolveFailure(out.str());
  }
  ghosted.reinit(locally_owned, locally_relevant, comm);
  ghosted = solution;

  // ½ ∫ σ:ε over the owned cells, summed over the ranks.
  const dl::FEValuesExtractors::Vector u(0);
  dl::FEValues<dim> fe_values(*mapping, *fe, *quadrature,
                              dl::update_gradients | dl::update_JxW_values);
  std::vector<dl::Tensor<2, dim>> gradients(quadrature->size());
  double energy = 0;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values[u].get_function_gradients(ghosted, gradients);
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      const Mat<dim> sigma = stress_of(gradients[q], cell->material_id());
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
          energy += 0.5 * sigma(a, b) * 0.5 * (gradients[q][a][b] + gradients[q][b][a]) *
                    fe_values.JxW(q);
    }
  }
  report.elastic_energy =
      dl::Utilities::MPI::sum(energy, comm) * (dim == 2 ? problem.thickness : 1);
}

template <int dim>
FemElasticity<dim>::FemElasticity(const FemProblem<dim>& problem, MPI_Comm comm)
    : impl_(std::make_unique<Impl>(problem, comm)) {
  const FemMesh& m = problem.mesh;
  if (m.degree < 1 || m.degree > 2)
    throw InputError("fem: Degree = " + std::to_string(m.degree) + ": expected 1 or 2");
  if (m.refinements < 0 || m.refinements > 12)
    throw InputError("fem: Refinements = " + std::to_string(m.refinements) + ": expected 0 to 12");
  for (int d = 0; d < dim; ++d) {
    if (m.cells[d] < 1)
      throw InputError("fem: cells per axis must be at least 1 (axis " + std::to_string(d) + ": " +
                       std::to_string(m.cells[d]) + ")");
    if (!(m.box_max[d] > m.box_min[d]))
      throw InputError("fem: the box is empty along axis " + std::to_string(d));
  }
  if (m.domain != FemDomainKind::box && m.domain != FemDomainKind::given && dim != 2)
    throw InputError("fem: the plate with a hole and the disk are 2D domains");
  if (m.domain == FemDomainKind::given) {
    if (m.shape != FemCellShape::simplex)
      throw InputError("fem: a given mesh has simplex cells (Cell shape = simplex)");
    if (m.cells_of_mesh.empty() || m.cell_material.size() != m.cells_of_mesh.size())
      throw InputError("fem: the given mesh has no cells or not one material id per cell");
    for (std::size_t c = 0; c < m.cells_of_mesh.size(); ++c) {
      for (int k = 0; k <= dim; ++k)
        if (m.cells_of_mesh[c][k] < 0 || std::size_t(m.cells_of_mesh[c][k]) >= m.vertices.size())
          throw InputError("fem: cell " + std::to_string(c) + " of the given mesh names vertex " +
                           std::to_string(m.cells_of_mesh[c][k]) + " of " +
                           std::to_string(m.vertices.size()));
      if (!problem.materials.empty() && !problem.materials.count(m.cell_material[c]))
        throw InputError("fem: cell " + std::to_string(c) + " has material id " +
                         std::to_string(m.cell_material[c]) + ", which has no material");
    }
  }
  if (m.domain == FemDomainKind::plate_with_hole) {
    const double half = 0.5 * std::min(m.box_max[0] - m.box_min[0], m.box_max[1] - m.box_min[1]);
    if (!(m.hole_radius > 0 && m.hole_radius < half))
      throw InputError("fem: hole radius " + std::to_string(m.hole_radius) +
                       " m: expected in (0, " + std::to_string(half) + ")");
  }
  if (m.domain == FemDomainKind::disk && !(m.radius > 0))
    throw InputError("fem: disk radius " + std::to_string(m.radius) + " m: expected > 0");
  std::vector<FemMaterial> all{problem.material};
  for (const auto& [id, mat] : problem.materials) all.push_back(mat);
  for (const FemMaterial& mat : all) {
    if (!(mat.youngs_modulus > 0) || !std::isfinite(mat.youngs_modulus))
      throw InputError("fem: Young's modulus " + std::to_string(mat.youngs_modulus) +
                       " Pa: expected > 0");
    if (!(mat.poisson_ratio > -1 && mat.poisson_ratio < 0.5))
      throw InputError("fem: Poisson ratio " + std::to_string(mat.poisson_ratio) +
                       ": expected in (-1, 0.5)");
  }
  if (problem.solver.solver != "cg" && problem.solver.solver != "direct")
    throw InputError("fem: Solver = " + problem.solver.solver + ": expected cg or direct");
  if (!(problem.solver.tolerance > 0 && problem.solver.tolerance < 1))
    throw InputError("fem: Tolerance = " + std::to_string(problem.solver.tolerance) +
                     ": expected in (0, 1)");
  if (!(problem.thickness > 0)) throw InputError("fem: thickness must be > 0");
  impl_->ids = boundary_ids(m, dim);
  for (const auto& bc : problem.dirichlet) impl_->boundary_id(bc.boundary);
  for (const auto& t : problem.traction) impl_->boundary_id(t.boundary);
  for (const auto& pc : problem.point_constraints)
    if (pc.component < 0 || pc.component >= dim)
      throw InputError("fem: point constraint component " + std::to_string(pc.component) +
                       ": expected 0 to " + std::to_string(dim - 1));
}

template <int dim>
FemElasticity<dim>::~FemElasticity() = default;

template <int dim>
const FemReport& FemElasticity<dim>::run(Timings& timings) {
  // This rank's wall times (no communicator: a section left by an exception must not wait for
  // the other ranks).
  dl::TimerOutput timer(std::cout, dl::TimerOutput::never, dl::TimerOutput::wall_times);
  {
    dl::TimerOutput::Scope t(timer, "fem.setup");
    impl_->setup();
  }
  {
    dl::TimerOutput::Scope t(timer, "fem.assemble");
    impl_->assemble();
  }
  {
    dl::TimerOutput::Scope t(timer, "fem.solve");
    impl_->solve();
  }
  for (const auto& [name, seconds] : timer.get_summary_data(dl::TimerOutput::total_wall_time))
    timings.add(name, seconds);
  return impl_->report;
}

template <int dim>
const FemReport& FemElasticity<dim>::report() const {
  return impl_->report;
}

namespace {

// Names the first point that no rank's cells hold (to the evaluation's tolerance).
template <int dim>
[[noreturn]] void throw_point_not_found(const dl::Utilities::MPI::RemotePointEvaluation<dim>& cache,
                                        const std::vector<dl::Point<dim>>& points) {
  std::ostringstream s;
  s << "fem: a point asked for lies outside the domain";
  for (unsigned int i = 0; i < points.size(); ++i)
    if (!cache.point_found(i)) {
      s << ": point " << i << " of " << points.size() << " at (" << points[i] << ")";
      break;
    }
  throw InputError(s.str());
}

}  // namespace

template <int dim>
std::vector<Vec<dim>> FemElasticity<dim>::displacement_at(
    const std::vector<Vec<dim>>& points) const {
  if (!impl_->problem.materials.empty()) return impl_->displacement_in_cells(points);
  std::vector<dl::Point<dim>> p;
  p.reserve(points.size());
  for (const auto& x : points) p.push_back(to_point<dim>(x));
  const auto values = dl::VectorTools::point_values<dim>(*impl_->mapping, impl_->dof_handler,
                                                         impl_->ghosted, p, impl_->points_cache);
  if (!impl_->points_cache.all_points_found()) throw_point_not_found(impl_->points_cache, p);
  std::vector<Vec<dim>> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int d = 0; d < dim; ++d) out[i][d] = values[i][d];
  return out;
}

template <int dim>
std::vector<Mat<dim>> FemElasticity<dim>::stress_at(const std::vector<Vec<dim>>& points) const {
  if (!impl_->problem.materials.empty()) return impl_->stress_in_cells(points);
  std::vector<dl::Point<dim>> p;
  p.reserve(points.size());
  for (const auto& x : points) p.push_back(to_point<dim>(x));
  const auto gradients = dl::VectorTools::point_gradients<dim>(
      *impl_->mapping, impl_->dof_handler, impl_->ghosted, p, impl_->points_cache);
  if (!impl_->points_cache.all_points_found()) throw_point_not_found(impl_->points_cache, p);
  std::vector<Mat<dim>> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    dl::Tensor<2, dim> g;
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b) g[a][b] = gradients[i][a][b];
    out[i] = impl_->stress_of(g, 0);
  }
  return out;
}

// Values where the material jumps (the composite domain): one cell holding the point (the same
// on every rank: each holds the whole mesh), evaluated by the rank that owns it, summed over
// the ranks. deal.II 9.4's RemotePointEvaluation lost a lattice node on a bridge's edge at
// np = 2 (serially found) on this mesh; this search finds it on every rank alike.
template <int dim>
template <typename Evaluate>
std::vector<double> FemElasticity<dim>::Impl::values_in_cells(const std::vector<Vec<dim>>& points,
                                                              int components,
                                                              Evaluate&& evaluate) const {
  if (points != located_points) {
    const dl::GridTools::Cache<dim> cache(triangulation, *mapping);
    located.clear();
    located_points.clear();
    std::size_t missing = 0, first_missing = 0;
    auto hint = triangulation.begin_active();
    for (std::size_t i = 0; i < points.size(); ++i) {
      located.push_back(
          dl::GridTools::find_active_cell_around_point(cache, to_point<dim>(points[i]), hint));
      if (located.back().first == triangulation.end()) {
        if (missing++ == 0) first_missing = i;
        continue;
      }
      hint = located.back().first;
    }
    if (missing > 0) {
      std::ostringstream s;
      s << "fem: " << missing << " of the " << points.size()
        << " points asked for lie outside the mesh, the first at ("
        << to_point<dim>(points[first_missing]) << ")";
      throw InputError(s.str());
    }
    located_points = points;
  }
  std::vector<double> values(points.size() * std::size_t(components), 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& [cell, reference] = located[i];
    if (!cell->is_locally_owned()) continue;
    const typename dl::DoFHandler<dim>::active_cell_iterator dof_cell(&triangulation, cell->level(),
                                                                      cell->index(), &dof_handler);
    evaluate(dof_cell, reference, values.data() + i * std::size_t(components));
  }
  std::vector<double> total(values.size());
  dl::Utilities::MPI::sum(values, comm, total);
  return total;
}

template <int dim>
std::vector<Vec<dim>> FemElasticity<dim>::Impl::displacement_in_cells(
    const std::vector<Vec<dim>>& points) const {
  const dl::FEValuesExtractors::Vector u(0);
  const auto values = values_in_cells(
      points, dim, [&](const auto& dof_cell, const dl::Point<dim>& reference, double* out) {
        dl::FEValues<dim> fe_values(*mapping, *fe, dl::Quadrature<dim>(reference),
                                    dl::update_values);
        fe_values.reinit(dof_cell);
        std::vector<dl::Tensor<1, dim>> one(1);
        fe_values[u].get_function_values(ghosted, one);
        for (int d = 0; d < dim; ++d) out[d] = one[0][d];
      });
  std::vector<Vec<dim>> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int d = 0; d < dim; ++d) out[i][d] = values[i * dim + std::size_t(d)];
  return out;
}

template <int dim>
std::vector<Mat<dim>> FemElasticity<dim>::Impl::stress_in_cells(
    const std::vector<Vec<dim>>& points) const {
  const dl::FEValuesExtractors::Vector u(0);
  // On straight simplices with P1/P2 the gradient is linear in a cell: one FEValues at the
  // reference vertices, interpolated with the point's barycentric coordinates (exact), instead
  // of constructing an FEValues per point.
  const bool linear_gradient = problem.mesh.shape == FemCellShape::simplex;
  std::unique_ptr<dl::FEValues<dim>> at_vertices;
  if (linear_gradient) {
    std::vector<dl::Point<dim>> vertices(dim + 1);
    for (int d = 0; d < dim; ++d) vertices[std::size_t(d) + 1][d] = 1;
    at_vertices = std::make_unique<dl::FEValues<dim>>(*mapping, *fe, dl::Quadrature<dim>(vertices),
                                                      dl::update_gradients);
  }
  std::vector<dl::Tensor<2, dim>> vertex_gradient(dim + 1);
  const auto values = values_in_cells(
      points, dim * dim, [&](const auto& dof_cell, const dl::Point<dim>& reference, double* out) {
        dl::Tensor<2, dim> gradient;
        if (linear_gradient) {
          at_vertices->reinit(dof_cell);
          (*at_vertices)[u].get_function_gradients(ghosted, vertex_gradient);
          double first = 1;  // barycentric weight of the reference origin
          for (int d = 0; d < dim; ++d) {
            gradient += reference[d] * vertex_gradient[std::size_t(d) + 1];
            first -= reference[d];
          }
          gradient += first * vertex_gradient[0];
        } else {
          dl::FEValues<dim> fe_values(*mapping, *fe, dl::Quadrature<dim>(reference),
                                      dl::update_gradients);
          fe_values.reinit(dof_cell);
          std::vector<dl::Tensor<2, dim>> one(1);
          fe_values[u].get_function_gradients(ghosted, one);
          gradient = one[0];
        }
        const Mat<dim> sigma = stress_of(gradient, dof_cell->material_id());
        for (int k = 0; k < dim * dim; ++k) out[k] = sigma(k % dim, k / dim);
      });
  std::vector<Mat<dim>> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < dim * dim; ++k) out[i](k % dim, k / dim) = values[i * dim * dim + k];
  return out;
}

template <int dim>
double FemElasticity<dim>::displacement_l2_error(const VectorField<dim>& exact) const {
  const Impl& m = *impl_;
  dl::Vector<float> cellwise(m.triangulation.n_active_cells());
  const auto q = m.error_quadrature();
  dl::VectorTools::integrate_difference(*m.mapping, m.dof_handler, m.ghosted,
                                        FieldFunction<dim>(exact), cellwise, *q,
                                        dl::VectorTools::L2_norm);
  return dl::VectorTools::compute_global_error(m.triangulation, cellwise, dl::VectorTools::L2_norm);
}

template <int dim>
Mat<dim> FemElasticity<dim>::mean_stress() const {
  const Impl& m = *impl_;
  dl::FEValues<dim> fe_values(*m.mapping, *m.fe, *m.quadrature,
                              dl::update_gradients | dl::update_JxW_values);
  const dl::FEValuesExtractors::Vector u(0);
  std::vector<dl::Tensor<2, dim>> gradients(m.quadrature->size());
  std::vector<double> sums(dim * dim + 1, 0.0);  // ∫σ, then the volume
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values[u].get_function_gradients(m.ghosted, gradients);
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      const Mat<dim> sigma = m.stress_of(gradients[q], cell->material_id());
      for (int k = 0; k < dim * dim; ++k) sums[k] += sigma(k % dim, k / dim) * fe_values.JxW(q);
      sums[dim * dim] += fe_values.JxW(q);
    }
  }
  std::vector<double> total(sums.size());
  dl::Utilities::MPI::sum(sums, m.comm, total);
  Mat<dim> out;
  const double volume =
      m.problem.mean_stress_volume > 0 ? m.problem.mean_stress_volume : total[dim * dim];
  for (int k = 0; k < dim * dim; ++k) out(k % dim, k / dim) = total[k] / volume;
  return out;
}

template <int dim>
double FemElasticity<dim>::stress_l2_error(
    const std::function<Mat<dim>(const Vec<dim>&)>& exact) const {
  const Impl& m = *impl_;
  const auto q = m.error_quadrature();
  dl::FEValues<dim> fe_values(
      *m.mapping, *m.fe, *q,
      dl::update_gradients | dl::update_quadrature_points | dl::update_JxW_values);
  const dl::FEValuesExtractors::Vector u(0);
  std::vector<dl::Tensor<2, dim>> gradients(q->size());
  double sum = 0;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values[u].get_function_gradients(m.ghosted, gradients);
    for (const unsigned int k : fe_values.quadrature_point_indices()) {
      const Mat<dim> difference = m.stress_of(gradients[k], cell->material_id()) -
                                  exact(to_vec<dim>(fe_values.quadrature_point(k)));
      sum += difference.squaredNorm() * fe_values.JxW(k);
    }
  }
  return std::sqrt(dl::Utilities::MPI::sum(sum, m.comm));
}

template <int dim>
void FemElasticity<dim>::output_results(const std::string& path) const {
  const Impl& m = *impl_;
  // Cell averages of the stress, von Mises and the material id as cell data.
  const unsigned int n_cells = m.triangulation.n_active_cells();
  const int n_stress = dim * (dim + 1) / 2;
  std::vector<dl::Vector<double>> stress(n_stress, dl::Vector<double>(n_cells));
  dl::Vector<double> von_mises(n_cells), material(n_cells);
  dl::FEValues<dim> fe_values(*m.mapping, *m.fe, *m.quadrature,
                              dl::update_gradients | dl::update_JxW_values);
  const dl::FEValuesExtractors::Vector u(0);
  std::vector<dl::Tensor<2, dim>> gradients(m.quadrature->size());
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values[u].get_function_gradients(m.ghosted, gradients);
    Mat<dim> mean = Mat<dim>::Zero();
    double volume = 0;
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      mean += m.stress_of(gradients[q], cell->material_id()) * fe_values.JxW(q);
      volume += fe_values.JxW(q);
    }
    mean /= volume;
    const unsigned int c = cell->active_cell_index();
    int s = 0;
    for (int a = 0; a < dim; ++a)
      for (int b = a; b < dim; ++b) stress[s++][c] = mean(a, b);
    // von Mises of the full 3×3 stress: σ_zz = 0 in plane stress, ν(σ_xx + σ_yy) in plane
    // strain.
    Mat<3> full = Mat<3>::Zero();
    full.topLeftCorner<dim, dim>() = mean;
    if (dim == 2 && m.problem.plane == PlaneModel::strain)
      full(2, 2) = m.material_of(cell->material_id()).poisson_ratio * mean.trace();
    const Mat<3> deviator = full - full.trace() / 3.0 * Mat<3>::Identity();
    von_mises[c] = std::sqrt(1.5 * deviator.squaredNorm());
    material[c] = cell->material_id();
  }
  dl::DataOut<dim> data_out;
  data_out.attach_dof_handler(m.dof_handler);
  std::vector<std::string> names(dim, "displacement");
  std::vector<dl::DataComponentInterpretation::DataComponentInterpretation> kinds(
      dim, dl::DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(m.ghosted, names, dl::DataOut<dim>::type_dof_data, kinds);
  const char* axes = "xyz";
  int s = 0;
  for (int a = 0; a < dim; ++a)
    for (int b = a; b < dim; ++b)
      data_out.add_data_vector(stress[s++], std::string("stress_") + axes[a] + axes[b]);
  data_out.add_data_vector(von_mises, "von_mises_stress");
  data_out.add_data_vector(material, "material_id");
  data_out.build_patches(*m.mapping, static_cast<unsigned int>(m.problem.mesh.degree),
                         dl::DataOut<dim>::curved_inner_cells);
  const std::string partial = path + ".partial";
  data_out.write_vtu_in_parallel(partial, m.comm);
  if (dl::Utilities::MPI::this_mpi_process(m.comm) == 0 &&
      std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("fem: cannot rename " + partial + " to " + path);
}

template Mat<2> isotropic_stress<2>(const Mat<2>&, const FemMaterial&, PlaneModel);
template Mat<3> isotropic_stress<3>(const Mat<3>&, const FemMaterial&, PlaneModel);
template class FemElasticity<2>;
template class FemElasticity<3>;

}  // namespace forcechain::coupling
