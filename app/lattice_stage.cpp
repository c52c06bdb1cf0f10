#include "app/lattice_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <optional>

#include "app/parameters.h"
#include "mesh/lattice_builder.h"
#include "mesh/phase_labelling.h"

namespace forcechain::app {

using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

template <int dim>
void LatticeStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Lattice");
  prm.declare_entry("Type", "random", Selection("random|triangular|fcc"),
                    "random: points with a minimum spacing, Delaunay-triangulated (2D and 3D); "
                    "triangular: the regular lattice in 2D; fcc: the regular lattice in 3D "
                    "(face-centred cubic, cube axes along x, y, z), nearest neighbours one bond "
                    "length apart.");
  prm.declare_entry(
      "Nodes per minimum diameter", "8", Double(1, 1000),
      "Resolution: the mean bond length is about d_min divided by this (random points "
      "are drawn with a rejection distance 1/1.45 of it in 2D, 1/1.51 in 3D; "
      "lattice.resolution reports the mean bond length / d_min achieved).");
  prm.declare_entry("Domain", "packing", Selection("packing|box"),
                    "packing: the packing's box (less Crop margin), labelled by its particles and "
                    "bridges; box: Box min and Box max, one homogeneous matrix phase and no "
                    "packing needed (the homogeneous limit: calibration, the continuum "
                    "comparison).");
  prm.declare_entry("Box min", dim == 2 ? "0, 0" : "0, 0, 0", Anything(),
                    "Domain = box: the lower corner [m].");
  prm.declare_entry("Box max", dim == 2 ? "1, 1" : "1, 1, 1", Anything(),
                    "Domain = box: the upper corner [m].");
  prm.declare_entry("Bond length", "0.05", Double(0),
                    "Domain = box: the mean bond length asked for [m] (Nodes per minimum "
                    "diameter is then unused).");
  prm.declare_entry("Shape", "box", Selection("box|plate with hole|disk"),
                    "The lattice's domain inside its box (2D): the box; the box less a circular "
                    "hole at its centre (set hole: the nodes whose cells reach into it); or the "
                    "disk at the box centre (sets rim, and top and bottom: the rim nodes within "
                    "Load arc of the vertical axis; corner: the lowest rim node).");
  prm.declare_entry("Radius", "0", Double(0),
                    "Shape = plate with hole: the hole's radius; disk: the disk's radius [m]; 0: a "
                    "fifth of the box width (hole) or half the smaller box edge (disk).");
  prm.declare_entry("Load arc", "6", Double(0, 90),
                    "Shape = disk: half-angle [degrees] of the top and bottom load sets.");
  prm.declare_entry("Realization", "0", Integer(0),
                    "Random points: which draw for this scene's Seed. 0 is the Seed's own; "
                    "k > 0 another, independent one over the same packing (an ensemble of "
                    "lattices of one geometry, to tell the lattice's scatter from its "
                    "resolution).");
  prm.declare_entry("Maximum consecutive failures", "2000", Integer(1),
                    "Random points: stop after this many consecutive rejected tries.");
  prm.declare_entry("Thickness", "1", Double(0),
                    "Out-of-plane thickness t [m] (2D only: stays 1 in 3D).");
  prm.declare_entry("Crop margin", "0", Double(0),
                    "The lattice domain is the packing box shrunk by this many d_max on each side "
                    "(cuts particles flat at the faces where the load is applied).");
  prm.declare_entry(
      "Matrix volume fraction", "0.01", Double(0, 1),
      "Target ρ^m: matrix volume / domain volume, reached by one bridge width factor.");
  prm.declare_entry("Matrix fraction tolerance", "1e-3", Double(0, 1),
                    "Relative tolerance on the matrix volume fraction reached; the lattice's node "
                    "volumes make it a step function of the bridge width.");
  prm.declare_entry("Fill pores", "false", Bool(),
                    "Fill all the pore space the bridges can reach (voidless, embedded packing); "
                    "Matrix volume fraction is then ignored.");
  prm.declare_entry(
      "Pore boundaries", "auto", Selection("auto|conforming|cut"),
      "auto: conforming where a lattice can conform (a 2D random lattice over a packing), "
      "else cut. conforming (2D, Type = random; asked for elsewhere it is an error): nodes on "
      "the solid's outline and mirror images beyond it, cells and facets cut at it, and the "
      "bridges' width set on the exact geometry (lattice.exact_matrix_volume_fraction) so "
      "that the lattice and the continuum (FEM/Domain = composite) share one solid; cut: the "
      "box's lattice less its pores' nodes and bonds, the bridges' width set on its cells "
      "(the solid ends at a staircase of whole cells, about a third of a bond length short of "
      "carrying its section at each free surface).");
  prm.declare_entry("Bridge maximum gap", "0.1", Double(0),
                    "Pairs whose gap is below this fraction of the smaller diameter get a bridge.");
  prm.declare_entry(
      "Floating pieces", "remove", Selection("remove|error"),
      "Clusters not connected to the Anchored sets: removed (and reported) or an error.");
  prm.declare_entry("Anchored sets", "corner", Anything(),
                    "Boundary sets a cluster must reach not to float (the corner node holds the "
                    "rigid-body modes in the default loading).");
  prm.leave_subsection();
}

template <int dim>
LatticeStage<dim>::LatticeStage(dealii::ParameterHandler& prm, const std::string& scene_dir) {
  prm.enter_subsection("Lattice");
  type_ = prm.get("Type");
  box_domain_ = prm.get("Domain") == "box";
  box_.min = parse_vector<dim>(prm.get("Box min"), entry_name("lattice", "Box min"));
  box_.max = parse_vector<dim>(prm.get("Box max"), entry_name("lattice", "Box max"));
  bond_length_ = prm.get_double("Bond length");
  const std::string shape = prm.get("Shape");
  shape_ = shape == "disk"              ? mesh::LatticeShape::disk
           : shape == "plate with hole" ? mesh::LatticeShape::plate_with_hole
                                        : mesh::LatticeShape::box;
  radius_ = prm.get_double("Radius");
  load_arc_degrees_ = prm.get_double("Load arc");
  nodes_per_d_min_ = prm.get_double("Nodes per minimum diameter");
  max_failures_ = prm.get_integer("Maximum consecutive failures");
  realization_ = prm.get_integer("Realization");
  thickness_ = prm.get_double("Thickness");
  crop_margin_ = prm.get_double("Crop margin");
  matrix_volume_fraction_ = prm.get_double("Matrix volume fraction");
  matrix_fraction_tolerance_ = prm.get_double("Matrix fraction tolerance");
  fill_pores_ = prm.get_bool("Fill pores");
  bridge_gap_ = prm.get_double("Bridge maximum gap");
  const std::string pore_boundaries = prm.get("Pore boundaries");
  conforming_ = pore_boundaries != "cut" && dim == 2 && type_ == "random" && !box_domain_;
  remove_floating_ = prm.get("Floating pieces") == "remove";
  anchored_sets_ = split_list(prm.get("Anchored sets"));
  prm.leave_subsection();
  require_entry(thickness_ > 0, entry_name("lattice", "Thickness"), std::to_string(thickness_),
                "a positive thickness");
  require_entry(!anchored_sets_.empty(), entry_name("lattice", "Anchored sets"), "(empty)",
                "at least one boundary set");
  if (box_domain_) {
    for (int d = 0; d < dim; ++d)
      require_entry(box_.max[d] > box_.min[d], entry_name("lattice", "Box max"),
                    figure(box_.max[d]), "above Box min on every axis");
    require_entry(bond_length_ > 0, entry_name("lattice", "Bond length"), figure(bond_length_),
                  "a positive length");
  }
  require_entry(dim == 2 || shape_ == mesh::LatticeShape::box, entry_name("lattice", "Shape"),
                shape, "box in 3D (the hole and the disk are 2D shapes)");
  // The 2D-only entries, set to other than their defaults in 3D, would be silently ignored.
  if constexpr (dim == 3) {
    require_entry(thickness_ == 1, entry_name("lattice", "Thickness"), figure(thickness_),
                  "1, its default, in 3D (the out-of-plane thickness is 2D-only)");
    require_entry(radius_ == 0, entry_name("lattice", "Radius"), figure(radius_),
                  "0, its default, in 3D (the hole's and the disk's radius are 2D-only)");
    require_entry(load_arc_degrees_ == 6, entry_name("lattice", "Load arc"),
                  figure(load_arc_degrees_),
                  "6, its default, in 3D (the disk's load arc is 2D-only)");
  }
  // A conforming lattice asked for where none can be built (auto, the default, falls back to
  // cut); on a box there are no pores to conform to.
  require_entry(pore_boundaries != "conforming" || conforming_ || box_domain_,
                entry_name("lattice", "Pore boundaries"), pore_boundaries,
                dim == 3 ? "auto or cut in 3D (the conforming lattice is 2D-only: a 3D lattice is "
                           "cut at the pores)"
                         : "auto or cut with Type = " + type_ +
                               " (only a random lattice conforms to the pores)");
  require_entry(type_ != (dim == 2 ? "fcc" : "triangular"), entry_name("lattice", "Type"), type_,
                dim == 2 ? "random or triangular in 2D (fcc is the 3D regular lattice)"
                         : "random or fcc in 3D (triangular is the 2D regular lattice)");
}

namespace {

// After void nodes are removed the default corner node may be gone: the corner is then the
// remaining bottom node nearest the (x min, y min) edge (it removes the rigid-body modes in the
// default loading).
template <int dim>
void restore_corner(LatticeGeometry<dim>& lattice) {
  auto& corner = lattice.boundary_nodes["corner"];
  if (!corner.empty()) return;
  const auto it = lattice.boundary_nodes.find("bottom");
  if (it == lattice.boundary_nodes.end() || it->second.empty()) return;
  corner.push_back(mesh::corner_node(lattice, it->second));
}

}  // namespace

template <int dim>
mesh::LatticeParameters LatticeStage<dim>::lattice_parameters(double bond_length,
                                                              const Box<dim>& domain) const {
  mesh::LatticeParameters lp;
  lp.type = type_ == "triangular" ? mesh::LatticeType::triangular
            : type_ == "fcc"      ? mesh::LatticeType::fcc
                                  : mesh::LatticeType::random;
  lp.spacing = lp.type == mesh::LatticeType::random
                   ? bond_length / mesh::random_mean_bond_over_spacing_of<dim>
                   : bond_length;
  lp.max_consecutive_failures = max_failures_;
  lp.thickness = thickness_;
  lp.shape = shape_;
  const double width = domain.extent()[0], smaller = domain.extent().minCoeff();
  lp.radius = radius_ > 0 ? radius_ : shape_ == mesh::LatticeShape::disk ? smaller / 2 : width / 5;
  lp.load_arc = load_arc_degrees_ * M_PI / 180;
  return lp;
}

template <int dim>
void LatticeStage<dim>::summarise(const LatticeGeometry<dim>& lattice, double spacing,
                                  Summary& s) const {
  s.set("lattice.type", type_);
  s.set("lattice.pore_boundaries", std::string(conforming_ ? "conforming" : "cut"));
  s.set("lattice.realization", static_cast<long long>(realization_));
  s.set("lattice.nodes", lattice.nodes());
  s.set("lattice.bonds", lattice.bonds());
  s.set("lattice.dofs", lattice.nodes() * (dim == 2 ? 3 : 6));
  s.set("lattice.spacing", spacing);
  // min facet area / mean bond length² (3D), min facet length / mean bond length (2D).
  s.set("lattice.smallest_facet_area", mesh::smallest_relative_facet(lattice));
  s.set("lattice.domain_volume", lattice.volume());
  s.set("lattice.domain_volume_error", lattice.domain_volume_error);
}

template <int dim>
std::string LatticeStage<dim>::random_stream_name() const {
  // Realization 0 keeps the stream every earlier lattice of this Seed was drawn from.
  return realization_ == 0 ? "lattice" : "lattice-" + std::to_string(realization_);
}

template <int dim>
void LatticeStage<dim>::run_box(RunContext<dim>& ctx) const {
  const mesh::LatticeParameters lp = lattice_parameters(bond_length_, box_);
  RandomStream random(ctx.seed, random_stream_name());
  {
    ScopedTimer timer(ctx.timings, "lattice.build");
    ctx.lattice = mesh::build_lattice<dim>(box_, lp, random, ctx.reporter);
  }
  const auto& lattice = *ctx.lattice;
  summarise(lattice, lp.spacing, ctx.summary);
  ctx.summary.set("lattice.mean_bond_length", mesh::mean_bond_length(lattice));
  ctx.reporter.message("lattice", std::to_string(lattice.nodes()) + " nodes, " +
                                      std::to_string(lattice.bonds()) +
                                      " bonds, one matrix phase (Domain = box)");
}

template <int dim>
void LatticeStage<dim>::run(RunContext<dim>& ctx) const {
  if (box_domain_) return run_box(ctx);
  require_input(ctx.packing.has_value(),
                "stage lattice needs a packing: add packing before lattice in Stages");
  const auto& packing = *ctx.packing;
  const double d_min = 2 * packing.min_radius();
  const double d_max = 2 * packing.max_radius();

  Box<dim> domain = packing.box;
  domain.min.array() += crop_margin_ * d_max;
  domain.max.array() -= crop_margin_ * d_max;
  require_entry((domain.extent().array() > 0).all(), entry_name("lattice", "Crop margin"),
                std::to_string(crop_margin_), "a margin that leaves a non-empty domain");
  if (type_ == "fcc" && dim == 3) {
    // As the triangular lattice's: the FCC layers are h/√2 apart on every axis, so the faces
    // carry nodes only if the domain holds whole layers.
    const double step = d_min / nodes_per_d_min_ / std::sqrt(2.0);
    for (int d = 0; d < dim; ++d)
      domain.max[d] = domain.min[d] + std::floor(domain.extent()[d] / step + 1e-9) * step;
    require_entry((domain.extent().array() > 0).all(),
                  entry_name("lattice", "Nodes per minimum diameter"), figure(nodes_per_d_min_),
                  "a resolution that fits one layer of the FCC lattice in the domain");
  }
  if (type_ == "triangular" && dim == 2) {
    // A regular lattice has nodes on the top and right faces only if the box holds whole rows
    // (h√3/2) and whole bonds (h): shrink the domain to the last row and column (the loaded
    // faces must carry nodes).
    const double h = d_min / nodes_per_d_min_;
    const double steps[2] = {h, h * std::sqrt(3.0) / 2};
    for (int d = 0; d < 2; ++d)
      domain.max[d] = domain.min[d] + std::floor(domain.extent()[d] / steps[d] + 1e-9) * steps[d];
    require_entry((domain.extent().array() > 0).all(),
                  entry_name("lattice", "Nodes per minimum diameter"), figure(nodes_per_d_min_),
                  "a resolution that fits one bond and one row of the triangular lattice in "
                  "the domain");
  }

  mesh::LatticeParameters lp = lattice_parameters(d_min / nodes_per_d_min_, domain);
  mesh::LabellingParameters lab;
  lab.matrix_volume_fraction = matrix_volume_fraction_;
  lab.fill_pores = fill_pores_;
  lab.tolerance = matrix_fraction_tolerance_;
  lab.bridge_max_gap_ratio = bridge_gap_;
  std::optional<mesh::SolidDomain> solid;
  if constexpr (dim == 2) {
    if (conforming_) {
      ScopedTimer timer(ctx.timings, "lattice.bridges");
      // Rows of d_min/200: the bridges' area to ~1e-5 of itself, far below the tolerance.
      const mesh::BridgeLayout layout = mesh::layout_bridges(packing, domain, lab, d_min / 200);
      solid.emplace(packing, domain, layout.pairs, layout.width_factor);
      lp.solid = &*solid;
      lab.given_width_factor = layout.width_factor;
      ctx.summary.set("lattice.exact_matrix_volume_fraction", layout.matrix_volume_fraction);
    }
  }
  RandomStream random(ctx.seed, random_stream_name());
  {
    ScopedTimer timer(ctx.timings, "lattice.build");
    ctx.lattice = mesh::build_lattice<dim>(domain, lp, random, ctx.reporter);
  }
  ctx.timings.record_memory("lattice.build");
  auto& lattice = *ctx.lattice;
  const std::size_t sampled_nodes = lattice.nodes();
  const double resolution = mesh::mean_bond_length(lattice) / d_min;

  mesh::LabellingReport labels;
  {
    ScopedTimer timer(ctx.timings, "lattice.label");
    labels = mesh::label_phases(lattice, packing, lab);
  }
  restore_corner(lattice);

  std::size_t floating_nodes = 0, floating_clusters = 0;
  {
    ScopedTimer timer(ctx.timings, "lattice.connectivity");
    const bool corner_moved = mesh::anchor_corner_in_loaded_piece(lattice);
    if (corner_moved)
      ctx.reporter.message("lattice",
                           "the corner node nearest the (x min, y min) edge lies in a piece that "
                           "does not reach the top: the corner is the nearest bottom node of one "
                           "that does");
    ctx.summary.set("lattice.corner_moved_to_loaded_piece", corner_moved);
    const auto connectivity = mesh::find_floating_pieces(lattice, anchored_sets_);
    floating_nodes = connectivity.floating_nodes;
    floating_clusters = connectivity.floating_clusters;
    if (floating_clusters > 0) {
      const std::string text = std::to_string(floating_clusters) + " floating pieces (" +
                               std::to_string(floating_nodes) +
                               " nodes) are not connected to the anchored sets";
      require_input(remove_floating_,
                    "lattice: " + text + "; set Floating pieces = remove to drop them");
      mesh::remove_floating_pieces(lattice, connectivity);
      mesh::anchor_corner_in_loaded_piece(lattice);  // compaction set it on the bottom anew
      ctx.reporter.message("lattice", "removed " + text);
    }
  }
  require_input(
      lattice.nodes() > 0 || floating_clusters == 0,
      "lattice: every piece of the lattice floats: none reaches the Anchored sets (" +
          [this] {
            std::string names;
            for (const auto& n : anchored_sets_) names += (names.empty() ? "" : ", ") + n;
            return names;
          }() +
          "), whose nodes all lie in voids. The faces cut no particle or bridge: set "
          "a Crop margin to cut the particles flat at the faces");
  require_input(lattice.nodes() > 0,
                "lattice: no node is left after labelling: the packing and "
                "the lattice domain do not overlap");

  std::size_t contact_bonds = 0;
  for (bool c : lattice.bond_is_contact) contact_bonds += c;
  auto& s = ctx.summary;
  summarise(lattice, lp.spacing, s);
  s.set("lattice.sampled_nodes", sampled_nodes);
  s.set("lattice.resolution", resolution);  // mean bond length / d_min
  s.set("lattice.nodes_per_d_min", 1.0 / resolution);
  // With Fill pores the Matrix volume fraction entry is ignored: it is no target.
  s.set("lattice.fill_pores", fill_pores_);
  if (!fill_pores_)
    s.set("lattice.target_matrix_volume_fraction", labels.target_matrix_volume_fraction);
  s.set("lattice.matrix_volume_fraction", labels.matrix_volume_fraction);
  s.set("lattice.pore_fraction_available", labels.pore_fraction_available);
  s.set("lattice.bridge_width_factor", labels.width_factor);
  s.set("lattice.bridges", labels.bridges);
  s.set("lattice.particle_nodes", labels.particle_nodes);
  s.set("lattice.matrix_nodes", labels.matrix_nodes);
  s.set("lattice.contact_bonds", contact_bonds);
  s.set("lattice.particle_volume_error", labels.particle_volume_error);
  s.set("lattice.removed_void_nodes", labels.removed_nodes);
  s.set("lattice.floating_clusters", floating_clusters);
  s.set("lattice.floating_nodes", floating_nodes);
  ctx.reporter.message(
      "lattice",
      std::to_string(lattice.nodes()) + " nodes, " + std::to_string(lattice.bonds()) +
          " bonds, resolution " + std::to_string(resolution) + " d_min, matrix fraction " +
          std::to_string(labels.matrix_volume_fraction) +
          (fill_pores_ ? std::string(" (Fill pores)")
                       : " (target " + std::to_string(labels.target_matrix_volume_fraction) + ")"));
}

template class LatticeStage<2>;
template class LatticeStage<3>;

}  // namespace forcechain::app
