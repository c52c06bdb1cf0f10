#include "app/fem_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <memory>

#include "app/lem_stage.h"
#include "app/parameters.h"
#include "core/errors.h"
#include "coupling/lattice_comparison.h"
#include "io/hdf5_file.h"
#include "mesh/composite_mesh.h"

namespace forcechain::app {

namespace {
// The axis of the bottom and top faces (lattice and FEM alike): the last one (y in 2D, z in 3D).
template <int dim>
constexpr int vertical = dim - 1;
// The composite's material ids: NodePhase's particle (1) and matrix (2), and the contacts.
constexpr int contact_material = 3;
}  // namespace

template <int dim>
void FemStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  using namespace dealii::Patterns;
  prm.enter_subsection("FEM");
  prm.declare_entry("Domain", "lattice", Selection("lattice|box|composite"),
                    "lattice: the lattice's domain box (and thickness), from the lattice stage "
                    "of this run or the LEM's Input; box: Box min and Box max below; "
                    "composite (2D, Cell shape = simplex): a conforming triangle mesh of the "
                    "packing's particles and the lattice's cementing bridges in the lattice's "
                    "box (CGAL), the pores left out, each cell its phase's material.");
  prm.declare_entry("Box min", dim == 2 ? "0, 0" : "0, 0, 0", Anything(),
                    "Lower corner of the box domain [m] (Domain = box).");
  prm.declare_entry("Box max", dim == 2 ? "1, 1" : "1, 1, 1", Anything(),
                    "Upper corner of the box domain [m] (Domain = box).");
  prm.declare_entry("Thickness", "1", Double(0),
                    "2D, Domain = box: thickness for reactions and energy [m] (stays 1 in 3D).");
  prm.declare_entry("Cell shape", "hypercube", Selection("hypercube|simplex"),
                    "hypercube: Q_k on quadrilaterals/hexahedra; simplex: P_k on "
                    "triangles/tetrahedra (each box cell split into 2 or 5).");
  prm.declare_entry("Degree", "1", Integer(1, 2), "Polynomial degree k of Q_k or P_k.");
  prm.declare_entry("Cell size", "0", Double(0),
                    "Target edge of the box cells [m]; 0: a quarter of the lattice's mean bond "
                    "length (Domain = lattice), the mean bond length (composite: the largest "
                    "triangle edge) or 1/32 of the shortest box edge.");
  prm.declare_entry("Young's modulus", "1e9", Double(0),
                    "E of the homogeneous continuum [Pa] (the lattice's effective modulus for "
                    "the homogeneous-limit comparison).");
  prm.declare_entry("Poisson ratio", "0.25", Double(-0.999, 0.499), "ν of the continuum.");
  prm.declare_entry("Plane", "strain", Selection("strain|stress"),
                    "2D: plane strain or stress (stays strain, the default, in 3D).");
  prm.declare_entry(
      "Material", "given", Selection("given|lattice calibration|lattice phases"),
      "given: Young's modulus, Poisson ratio and Plane above. lattice calibration: "
      "the E and ν the calibration stage measured on the lattice (run it before "
      "fem), in plane stress in 2D, which has the lattice's in-plane stiffness. "
      "lattice phases (Domain = composite, facet springs): each phase's continuum "
      "of the LEM's bonds, E = 2 E_b (1 + α)/(3 + α), ν = (1 − α)/(3 + α) (physics.md "
      "§2; exact for α = 1 on any lattice), plane stress, and the interface's where "
      "two particles' outlines overlap (their contact); run lem before fem.");
  prm.declare_entry("Loading", "vertical compression",
                    Selection("vertical compression|bonded platens|custom"),
                    "vertical compression: the LEM's (bottom held vertically, the bottom-left "
                    "corner also horizontally, top displaced vertically, lateral faces free); "
                    "bonded platens: bottom and top also held horizontally (no slip); custom: "
                    "Boundary conditions below.");
  prm.declare_entry("Vertical strain", "1e-4", Double(-0.1, 0.1),
                    "Imposed shortening of the height ε: top displaced by −ε·H.");
  prm.declare_entry("Boundary conditions", "", Anything(),
                    "Loading = custom: \"set:component:kind:value; ...\" as the LEM's, with sets "
                    "bottom, top, left, right (front, back), corner; components x, y (z); kind "
                    "displacement [m] or force [N] (a uniform traction over the face).");
  prm.enter_subsection("Solver");
  prm.declare_entry("Type", "cg", Selection("cg|direct"),
                    "cg: CG + ML smoothed aggregation; direct: Amesos KLU.");
  prm.declare_entry("Tolerance", "1e-10", Double(0, 1), "Relative residual ‖b − Ku‖/‖b‖.");
  prm.declare_entry("Maximum iterations", "5000", Integer(1), "Iteration cap of CG.");
  prm.leave_subsection();
  prm.leave_subsection();
}

template <int dim>
FemStage<dim>::FemStage(dealii::ParameterHandler& prm, const std::string&) {
  prm.enter_subsection("FEM");
  domain_ = prm.get("Domain");
  box_.min = parse_vector<dim>(prm.get("Box min"), entry_name("fem", "Box min"));
  box_.max = parse_vector<dim>(prm.get("Box max"), entry_name("fem", "Box max"));
  thickness_ = prm.get_double("Thickness");
  mesh_.shape = prm.get("Cell shape") == "simplex" ? coupling::FemCellShape::simplex
                                                   : coupling::FemCellShape::hypercube;
  mesh_.degree = prm.get_integer("Degree");
  cell_size_ = prm.get_double("Cell size");
  material_.youngs_modulus = prm.get_double("Young's modulus");
  material_.poisson_ratio = prm.get_double("Poisson ratio");
  plane_ =
      prm.get("Plane") == "stress" ? coupling::PlaneModel::stress : coupling::PlaneModel::strain;
  material_kind_ = prm.get("Material");
  loading_ = prm.get("Loading");
  vertical_strain_ = prm.get_double("Vertical strain");
  custom_conditions_ = parse_boundary_conditions<dim>(prm.get("Boundary conditions"),
                                                      entry_name("fem", "Boundary conditions"));
  prm.enter_subsection("Solver");
  solver_.solver = prm.get("Type");
  solver_.tolerance = prm.get_double("Tolerance");
  solver_.max_iterations = prm.get_integer("Maximum iterations");
  prm.leave_subsection();
  prm.leave_subsection();

  require_entry(material_.youngs_modulus > 0, entry_name("fem", "Young's modulus"),
                figure(material_.youngs_modulus), "a positive modulus");
  if (domain_ == "box")
    for (int d = 0; d < dim; ++d)
      require_entry(box_.max[d] > box_.min[d], entry_name("fem", "Box max"), figure(box_.max[d]),
                    "above Box min on every axis");
  // The 2D-only entries, set to other than their defaults in 3D, would be silently ignored.
  if constexpr (dim == 3) {
    require_entry(thickness_ == 1, entry_name("fem", "Thickness"), figure(thickness_),
                  "1, its default, in 3D (the out-of-plane thickness is 2D-only)");
    require_entry(plane_ == coupling::PlaneModel::strain, entry_name("fem", "Plane"), "stress",
                  "strain, its default, in 3D (plane stress and strain are 2D-only models)");
  }
  if (domain_ == "composite") {
    require_entry(dim == 2, entry_name("fem", "Domain"), domain_, "lattice or box in 3D");
    require_entry(mesh_.shape == coupling::FemCellShape::simplex, entry_name("fem", "Cell shape"),
                  "hypercube", "simplex when Domain = composite");
  }
  require_entry(material_kind_ != "lattice phases" || domain_ == "composite",
                entry_name("fem", "Material"), material_kind_,
                "given or lattice calibration unless Domain = composite");
  if (loading_ == "custom") {
    require_entry(!custom_conditions_.empty(), entry_name("fem", "Boundary conditions"), "(empty)",
                  "at least one condition when Loading = custom");
    for (const auto& bc : custom_conditions_)
      require_entry(bc.component < dim, entry_name("fem", "Boundary conditions"),
                    bc.set + ":" + std::to_string(bc.component),
                    "a displacement component (the continuum has no rotations)");
  }
}

template <int dim>
coupling::FemProblem<dim> FemStage<dim>::problem(const Box<dim>& box, double thickness,
                                                 double cell_size,
                                                 const coupling::FemMaterial& material,
                                                 coupling::PlaneModel plane,
                                                 const FemShape& shape) const {
  coupling::FemProblem<dim> p;
  p.mesh = mesh_;
  p.mesh.domain = shape.kind;
  for (int d = 0; d < dim; ++d) {
    p.mesh.box_min[d] = box.min[d];
    p.mesh.box_max[d] = box.max[d];
    p.mesh.center[d] = 0.5 * (box.min[d] + box.max[d]);
  }
  const Vec<dim> extent = box.extent();
  const double h = cell_size;  // run() has chosen it
  long long cells = 1;
  if (shape.kind == coupling::FemDomainKind::given) {
    cells = 0;  // counted by the composite mesh's own cap
  } else if (shape.kind == coupling::FemDomainKind::box) {
    for (int d = 0; d < dim; ++d) {
      p.mesh.cells[d] = std::max(1, static_cast<int>(std::lround(extent[d] / h)));
      cells *= p.mesh.cells[d];
    }
  } else {
    // The generators' coarse cells are about half the disk's radius or of the plate's half
    // width across: refine until they reach h.
    const bool disk = shape.kind == coupling::FemDomainKind::disk;
    (disk ? p.mesh.radius : p.mesh.hole_radius) = shape.radius;
    p.mesh.load_arc = disk ? shape.load_arc : 0.0;
    const double coarse = 0.5 * (disk ? shape.radius : 0.5 * extent.minCoeff());
    p.mesh.refinements = std::max(0, static_cast<int>(std::ceil(std::log2(coarse / h) - 1e-9)));
    cells = static_cast<long long>(box.volume() / (h * h));
  }
  require_entry(cells <= 4000000, entry_name("fem", "Cell size"), figure(h),
                "a size giving at most 4e6 cells (" + std::to_string(cells) + " here)");
  p.material = material;
  p.plane = plane;
  p.thickness = thickness;
  p.solver = solver_;
  const double height = extent[vertical<dim>];
  const auto constant = [](Vec<dim> v) { return [v](const Vec<dim>&) { return v; }; };
  std::array<bool, dim> only_vertical{}, all{};
  only_vertical[vertical<dim>] = true;
  all.fill(true);
  Vec<dim> down = Vec<dim>::Zero();
  down[vertical<dim>] = -vertical_strain_ * height;
  // The lattice's corner nodes: the bottom's ends, or the disk's lowest point.
  const auto corner_point = [&](const std::string& set) {
    Vec<dim> point = box.min;
    if (set == "corner-right") point[0] = box.max[0];
    if (shape.kind == coupling::FemDomainKind::disk) {
      point = 0.5 * (box.min + box.max);
      point[vertical<dim>] -= shape.radius;
    }
    if (shape.corner && set == "corner") point = *shape.corner;
    return point;
  };
  if (loading_ == "vertical compression") {
    // The LEM's supports: the bottom held vertically, its first corner in every other
    // direction (a statically determinate rest of the rigid-body modes in 2D; in 3D the
    // corner and the bottom's far x corner along y).
    p.dirichlet.push_back({"bottom", only_vertical, constant(Vec<dim>::Zero())});
    for (int c = 0; c < dim; ++c)
      if (c != vertical<dim>) p.point_constraints.push_back({corner_point("corner"), c, 0.0});
    if (dim == 3) {
      Vec<dim> far = box.min;
      far[0] = box.max[0];
      p.point_constraints.push_back({far, 1, 0.0});  // y: the rotation about the vertical z
    }
    p.dirichlet.push_back({"top", only_vertical, constant(down)});
  } else if (loading_ == "bonded platens") {
    p.dirichlet.push_back({"bottom", all, constant(Vec<dim>::Zero())});
    p.dirichlet.push_back({"top", all, constant(down)});
  } else {
    for (const auto& bc : custom_conditions_) {
      Vec<dim> value = Vec<dim>::Zero();
      value[bc.component] = bc.value;
      if (bc.set == "corner" || bc.set == "corner-right") {
        require_entry(bc.kind == lattice::LoadKind::displacement,
                      entry_name("fem", "Boundary conditions"), bc.set + ":force",
                      "a displacement at the corner");
        p.point_constraints.push_back({corner_point(bc.set), bc.component, bc.value});
      } else if (bc.kind == lattice::LoadKind::displacement) {
        std::array<bool, dim> mask{};
        mask[bc.component] = true;
        p.dirichlet.push_back({bc.set, mask, constant(value)});
      } else {
        // A total force as a uniform traction: divided by the face's area (× thickness); on a
        // disk's load arc, by the arc's length 2 R θ.
        const int axis = bc.set == "left" || bc.set == "right"   ? 0
                         : bc.set == "bottom" || bc.set == "top" ? 1
                                                                 : 2;
        double area = (dim == 2 ? thickness : 1.0);
        if (shape.kind == coupling::FemDomainKind::disk)
          area *= 2 * shape.radius * shape.load_arc;
        else
          for (int d = 0; d < dim; ++d)
            if (d != axis) area *= extent[d];
        p.traction.push_back({bc.set, constant(Vec<dim>(value / area))});
      }
    }
  }
  return p;
}

template <int dim>
void FemStage<dim>::compare_with_lattice(RunContext<dim>& ctx,
                                         const coupling::FemElasticity<dim>& fem, double cell_size,
                                         const std::vector<Vec<dim>>* points) const {
  ScopedTimer timer(ctx.timings, "fem.compare");
  const auto c =
      coupling::compare_lattice_with_continuum(*ctx.lattice, *ctx.lem, fem, cell_size, points);
  auto& summary = ctx.summary;
  summary.set("fem.l2_error_vs_lattice.displacement", c.displacement);
  summary.set("fem.l2_error_vs_lattice.displacement_modulo_translation",
              c.displacement_modulo_translation);
  summary.set("fem.l2_error_vs_lattice.stress_yy", c.stress_yy);
  summary.set("fem.l2_error_vs_lattice.stress", c.stress);
  summary.set("fem.mean_stress_yy_vs_lattice", c.mean_stress_yy);
  summary.set("fem.mean_stress_vs_lattice", c.mean_stress);
  ctx.reporter.message("fem",
                       "against the lattice at its " + std::to_string(ctx.lattice->nodes()) +
                           " nodes: displacement " + figure(c.displacement, 3) + ", σ_yy " +
                           figure(c.stress_yy, 3) + ", σ " + figure(c.stress, 3) +
                           " (relative L2); mean σ_yy LEM/FEM " +
                           figure(1 + c.mean_stress_yy * (c.mean_stress_yy_fem < 0 ? -1 : 1), 4) +
                           ", mean σ difference " + figure(c.mean_stress, 3));
  for (const auto& [phase, d] : c.stress_yy_distribution) {
    const std::string key = "fem.stress_yy_distribution." + phase + ".";
    summary.set(key + "nodes", static_cast<long long>(d.nodes));
    summary.set(key + "mean_lem", d.mean_lem);
    summary.set(key + "mean_fem", d.mean_fem);
    summary.set(key + "spread_lem", d.spread_lem);
    summary.set(key + "spread_fem", d.spread_fem);
    summary.set(key + "ks_distance", d.ks_distance);
    ctx.reporter.message(
        "fem", "σ_yy over the " + std::to_string(d.nodes) + " " + phase + " nodes: mean LEM/FEM " +
                   figure(d.mean_lem / (d.mean_fem != 0 ? d.mean_fem : 1), 4) + ", spread " +
                   figure(d.spread_lem, 3) + " / " + figure(d.spread_fem, 3) + ", KS distance " +
                   figure(d.ks_distance, 3));
  }
  // results.h5 /fem: the continuum at the lattice nodes and its difference from the lattice
  // (u_lem − u_fem, σ_lem − σ_fem), in the lattice's node order.
  std::vector<double> u, sigma, du, dsigma;
  for (std::size_t a = 0; a < c.fem_displacement.size(); ++a) {
    for (int i = 0; i < dim; ++i) {
      u.push_back(c.fem_displacement[a][i]);
      du.push_back(ctx.lem->displacement[a][i] - c.fem_displacement[a][i]);
      for (int j = 0; j < dim; ++j) {
        sigma.push_back(c.fem_stress[a](i, j));
        dsigma.push_back(ctx.lem->node_stress[a](i, j) - c.fem_stress[a](i, j));
      }
    }
  }
  const std::size_t n = c.fem_displacement.size();
  ctx.results_writers.push_back([u, sigma, du, dsigma, n](io::H5File& file) {
    file.write("/fem/node_displacement", u, n, dim, "m");
    file.write("/fem/node_stress", sigma, {n, std::size_t(dim), std::size_t(dim)}, "Pa");
    file.write("/fem/node_displacement_difference", du, n, dim, "m");
    file.write("/fem/node_stress_difference", dsigma, {n, std::size_t(dim), std::size_t(dim)},
               "Pa");
  });
  ctx.fem_comparison = c;
}

template <int dim>
std::map<int, coupling::FemMaterial> FemStage<dim>::phase_materials(RunContext<dim>& ctx) const {
  require_input(ctx.lem_model.has_value(),
                "stage fem with Material = lattice phases needs the lem stage before it in Stages");
  const lattice::LemModel& model = *ctx.lem_model;
  require_input(model.element == lattice::BondElement::facet_spring,
                "stage fem: Material = lattice phases takes the continuum of facet springs "
                "(LEM/Element = facet spring); set FEM/Material = given for beams");
  const double alpha = model.shear_ratio;
  const double scale = (dim == 2 ? 2 * (1 + alpha) / (3 + alpha) : (2 + 3 * alpha) / (4 + alpha));
  const double nu = (1 - alpha) / (dim == 2 ? 3 + alpha : 4 + alpha);
  std::map<int, coupling::FemMaterial> materials;
  materials[int(NodePhase::particle)] = {scale * model.particle.youngs_modulus, nu};
  materials[int(NodePhase::matrix)] = {scale * model.matrix.youngs_modulus, nu};
  materials[contact_material] = {scale * model.interface.youngs_modulus, nu};
  ctx.reporter.message("fem", "materials from the LEM's facet springs (α = " + figure(alpha, 4) +
                                  "): particle E = " + figure(materials[1].youngs_modulus, 6) +
                                  " Pa, matrix E = " + figure(materials[2].youngs_modulus, 6) +
                                  " Pa, contacts (two particles' "
                                  "overlap, the LEM's interface bonds) E = " +
                                  figure(materials[contact_material].youngs_modulus, 6) +
                                  " Pa, ν = " + figure(nu, 4) +
                                  (dim == 2 ? " (plane stress)" : ""));
  return materials;
}

template <int dim>
std::vector<Vec<dim>> FemStage<dim>::mesh_composite(RunContext<dim>& ctx, double cell_size,
                                                    coupling::FemProblem<dim>& p) const {
  if constexpr (dim != 2) {
    throw InputError("stage fem: Domain = composite is 2D");
  } else {
    const auto& lattice = *ctx.lattice;
    require_input(ctx.packing.has_value() && lattice.hole_radius == 0 && lattice.disk_radius == 0,
                  "stage fem with Domain = composite needs the packing and a lattice over it "
                  "(Lattice/Domain = packing) in this run");
    ScopedTimer timer(ctx.timings, "fem.mesh");
    double lattice_matrix = 0;
    for (std::size_t a = 0; a < lattice.nodes(); ++a)
      if (lattice.node_phase[a] == NodePhase::matrix) lattice_matrix += lattice.node_volume[a];
    lattice_matrix /= lattice.box.volume();
    mesh::CompositeMeshParameters parameters;
    parameters.cell_size = cell_size;
    mesh::CompositeMeshReport r;
    const Vec<2> anchor =
        p.point_constraints.empty() ? lattice.box.min : p.point_constraints[0].point;
    const auto mesh =
        mesh::build_composite_mesh(*ctx.packing, lattice.box, lattice.bridge_pairs,
                                   lattice.bridge_width_factor, anchor, parameters, &r);
    p.mesh.vertices.clear();
    for (const auto& x : mesh.vertex) p.mesh.vertices.push_back(Vec<3>(x[0], x[1], 0));
    p.mesh.cells_of_mesh.clear();
    for (const auto& c : mesh.cell) p.mesh.cells_of_mesh.push_back({c[0], c[1], c[2], -1});
    p.mesh.cell_material.clear();
    for (std::size_t c = 0; c < mesh.cells(); ++c)
      p.mesh.cell_material.push_back(mesh.cell_is_contact[c] ? contact_material
                                                             : int(mesh.cell_phase[c]));
    if (material_kind_ == "lattice phases") {
      p.materials = phase_materials(ctx);
    } else {
      p.materials = {{int(NodePhase::particle), p.material},
                     {int(NodePhase::matrix), p.material},
                     {contact_material, p.material}};
    }
    p.mean_stress_volume = lattice.box.volume();  // the sample's, pores included (as the LEM's)
    auto& summary = ctx.summary;
    summary.set("fem.composite.vertices", static_cast<long long>(r.vertices));
    summary.set("fem.composite.particle_cells", static_cast<long long>(r.particle_cells));
    summary.set("fem.composite.matrix_cells", static_cast<long long>(r.matrix_cells));
    summary.set("fem.composite.contact_cells", static_cast<long long>(r.contact_cells));
    summary.set("fem.composite.removed_cells", static_cast<long long>(r.removed_cells));
    summary.set("fem.composite.particle_volume_error", r.particle_volume_error);
    summary.set("fem.composite.matrix_volume_fraction", r.matrix_volume_fraction);
    summary.set("fem.composite.min_angle_deg", r.min_angle * 180 / M_PI);
    ctx.reporter.message(
        "fem",
        "composite mesh: " + std::to_string(r.cells) + " triangles (" +
            std::to_string(r.particle_cells) + " particle, " + std::to_string(r.matrix_cells) +
            " matrix, " + std::to_string(r.contact_cells) + " in contacts), " +
            std::to_string(r.vertices) + " vertices; matrix volume fraction " +
            figure(r.matrix_volume_fraction, 4) + " (lattice " + figure(lattice_matrix, 4) +
            "), particle area error " + figure(r.particle_volume_error, 3) + ", smallest angle " +
            figure(r.min_angle * 180 / M_PI, 3) + "°" +
            (r.removed_cells ? ", " + std::to_string(r.removed_cells) + " floating cells removed"
                             : std::string()));
    return mesh::points_in_mesh(mesh, lattice.node_position);
  }
}

template <int dim>
void FemStage<dim>::run(RunContext<dim>& ctx) const {
  Box<dim> box = box_;
  double thickness = thickness_;
  const bool on_lattice = domain_ == "lattice" || domain_ == "composite";
  if (on_lattice) {
    require_input(ctx.lattice.has_value(),
                  "stage fem with Domain = " + domain_ +
                      " needs a lattice: add lattice (and lem) before fem in Stages, or set "
                      "Domain = box");
    box = ctx.lattice->box;
    thickness = ctx.lattice->thickness;
  }
  double cell_size = cell_size_;
  if (on_lattice && cell_size_ == 0) {
    // A quarter of the mean bond length: the continuum resolves what the lattice does; on a
    // composite the mean bond length (the mesh also grades down into the gaps and contacts).
    const auto& lattice = *ctx.lattice;
    double length = 0;
    for (const auto& bond : lattice.bond_nodes)
      length += (lattice.node_position[bond[1]] - lattice.node_position[bond[0]]).norm();
    const double fraction = domain_ == "composite" ? 1.0 : 0.25;
    if (!lattice.bond_nodes.empty()) cell_size = fraction * length / lattice.bond_nodes.size();
  }
  coupling::FemMaterial material = material_;
  coupling::PlaneModel plane = plane_;
  if (material_kind_ == "lattice calibration") {
    require_input(ctx.calibration.has_value(),
                  "stage fem with Material = lattice calibration needs the calibration stage "
                  "before it in Stages");
    material = {ctx.calibration->youngs_modulus, ctx.calibration->poisson_ratio};
    plane = coupling::PlaneModel::stress;
    require_input(material.poisson_ratio > -0.999 && material.poisson_ratio < 0.499,
                  "stage fem: the lattice's calibrated Poisson ratio " +
                      figure(material.poisson_ratio, 4) + " is outside (−1, 0.5)");
    ctx.reporter.message(
        "fem", "material from the lattice calibration: E = " + figure(material.youngs_modulus, 6) +
                   " Pa, ν = " + figure(material.poisson_ratio, 4) +
                   (dim == 2 ? " (plane stress)" : ""));
  }
  ctx.summary.set("fem.youngs_modulus", material.youngs_modulus);
  ctx.summary.set("fem.poisson_ratio", material.poisson_ratio);
  FemShape shape;
  if (domain_ == "lattice" && ctx.lattice->hole_radius > 0)
    shape = {coupling::FemDomainKind::plate_with_hole, ctx.lattice->hole_radius, 0.0, {}};
  if (domain_ == "lattice" && ctx.lattice->disk_radius > 0)
    shape = {coupling::FemDomainKind::disk, ctx.lattice->disk_radius, ctx.lattice->load_arc, {}};
  if (cell_size == 0) cell_size = box.extent().minCoeff() / 32;
  std::vector<Vec<dim>> composite_points;
  if (domain_ == "composite") {
    shape.kind = coupling::FemDomainKind::given;
    const auto corner = ctx.lattice->boundary_nodes.find("corner");
    if (corner != ctx.lattice->boundary_nodes.end() && !corner->second.empty())
      shape.corner = ctx.lattice->node_position[std::size_t(corner->second.front())];
    if (material_kind_ == "lattice phases") plane = coupling::PlaneModel::stress;
  }
  auto fem_problem = problem(box, thickness, cell_size, material, plane, shape);
  if (domain_ == "composite") composite_points = mesh_composite(ctx, cell_size, fem_problem);
  auto fem = std::make_shared<coupling::FemElasticity<dim>>(fem_problem, ctx.comm);
  const coupling::FemReport& r = fem->run(ctx.timings);
  auto& summary = ctx.summary;
  const bool simplex = mesh_.shape == coupling::FemCellShape::simplex;
  summary.set("fem.element", std::string(simplex ? "P" : "Q") + std::to_string(mesh_.degree));
  summary.set("fem.dofs", r.dofs);
  summary.set("fem.cells", r.cells);
  summary.set("fem.iterations", r.iterations);
  summary.set("fem.relative_residual", r.relative_residual);
  summary.set("fem.converged", r.converged);
  summary.set("fem.solver", r.solver_description);
  summary.set("fem.elastic_energy", r.elastic_energy);
  const Mat<dim> mean = fem->mean_stress();
  const char* axes = "xyz";
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j)
      summary.set(std::string("fem.mean_stress.") + axes[i] + axes[j], mean(i, j));
  ctx.reporter.message("fem", std::to_string(r.dofs) + " DOF (" + (simplex ? "P" : "Q") +
                                  std::to_string(mesh_.degree) + ", " + std::to_string(r.cells) +
                                  " cells), " + r.solver_description + ": " +
                                  std::to_string(r.iterations) + " iterations, relative residual " +
                                  figure(r.relative_residual, 3));
  if (ctx.lattice && ctx.lem && on_lattice)
    compare_with_lattice(ctx, *fem, cell_size,
                         composite_points.empty() ? nullptr : &composite_points);
  ctx.fem = fem;
}

template class FemStage<2>;
template class FemStage<3>;

}  // namespace forcechain::app
