#include "app/packing_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <filesystem>

#include "app/parameters.h"
#include "core/packing_generation.h"
#include "io/packing_import.h"
#include "io/results_file.h"

namespace forcechain::app {

using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

template <int dim>
void PackingStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Packing");
  prm.declare_entry("Source", "deposition", Selection("deposition|random sequential addition|file"),
                    "How the particles are made: sequential deposition (dense, contact-connected), "
                    "random sequential addition (loose), or read from File.");
  prm.declare_entry("File", "", Anything(),
                    "Packing to import when Source = file: CSV (x y [z] r per line), HDF5 "
                    "(/packing of a results.h5) or LAMMPS/LIGGGHTS dump (.dump).");
  prm.declare_entry("Particles", "500", Integer(1),
                    "Number of particles (deposition; also the cap for RSA).");
  prm.declare_entry("Size distribution", "uniform by volume",
                    Selection("uniform by volume|uniform by number|monodisperse"),
                    "Uniform by volume: equal particle volume per size class, P(d) ∝ d^-dim.");
  prm.declare_entry("Minimum diameter", "1e-3", Double(0), "d_min [m].");
  prm.declare_entry("Maximum diameter", "3e-3", Double(0), "d_max [m] (≥ d_min).");
  prm.declare_entry("Width", "0", Double(0),
                    "Deposition: box width W along x [m]; 0 chooses it from the expected solid "
                    "fraction (0.8 for disks, 0.58 for spheres) so the heap is as high as wide.");
  prm.declare_entry(
      "Depth", "0", Double(0),
      "Deposition in 3D: box depth D along y [m] (z is vertical); 0 chooses it likewise (Width "
      "and Depth both 0: a cubic heap). Must stay 0 in 2D.");
  prm.declare_entry("Trim top", "1", Double(0),
                    "Deposition: the rough top layer is cut this many d_max below the lowest point "
                    "of the heap's surface (0: no cut).");
  prm.declare_entry("Box size", dim == 2 ? "0.05, 0.05" : "0.05, 0.05, 0.05", Anything(),
                    "Random sequential addition: box extent [m], one number per axis; 0 on "
                    "every axis: a cube that holds Particles at Solid fraction.");
  prm.declare_entry("Periodic", "false", Bool(),
                    "Random sequential addition: periodic on every axis (overlaps checked with "
                    "the nearest image), e.g. for a periodic MD cell. File: make every axis "
                    "periodic.");
  prm.declare_entry("Solid fraction", "0.5", Double(0, 0.9),
                    "Random sequential addition: target solid fraction.");
  prm.declare_entry("Allow overlaps", "false", Bool(),
                    "Imported packings: accept overlapping particles (reported either way).");
  prm.declare_entry("Overlap tolerance", "1e-6", Double(0),
                    "Overlaps below this fraction of the smaller radius are not overlaps.");
  prm.declare_entry(
      "Contact tolerance", "1e-6", Double(0),
      "Pairs with a gap below this fraction of the smaller radius touch (coordination).");
  prm.leave_subsection();
}

template <int dim>
PackingStage<dim>::PackingStage(dealii::ParameterHandler& prm, const std::string& scene_dir) {
  prm.enter_subsection("Packing");
  source_ = prm.get("Source");
  file_ = resolve_input_path(prm.get("File"), scene_dir);
  prm.set("File", file_);  // scene.resolved.prm records the file actually read
  particles_ = prm.get_integer("Particles");
  sizes_.kind = parse_size_distribution_kind(prm.get("Size distribution"));
  sizes_.d_min = prm.get_double("Minimum diameter");
  sizes_.d_max = prm.get_double("Maximum diameter");
  width_ = prm.get_double("Width");
  depth_ = prm.get_double("Depth");
  trim_top_ = prm.get_double("Trim top");
  const std::string box_size = prm.get("Box size");
  box_size_ = parse_vector<dim>(box_size, entry_name("packing", "Box size"));
  solid_fraction_ = prm.get_double("Solid fraction");
  periodic_ = prm.get_bool("Periodic");
  allow_overlaps_ = prm.get_bool("Allow overlaps");
  overlap_tolerance_ = prm.get_double("Overlap tolerance");
  contact_tolerance_ = prm.get_double("Contact tolerance");
  prm.leave_subsection();

  if (sizes_.kind == SizeDistributionKind::monodisperse) sizes_.d_min = sizes_.d_max;
  require_entry(sizes_.d_min > 0, entry_name("packing", "Minimum diameter"),
                std::to_string(sizes_.d_min), "a positive diameter");
  require_entry(sizes_.d_max >= sizes_.d_min, entry_name("packing", "Maximum diameter"),
                std::to_string(sizes_.d_max),
                "at least the minimum diameter " + std::to_string(sizes_.d_min));
  if (source_ == "file") {
    require_entry(!file_.empty(), entry_name("packing", "File"), "(empty)",
                  "a packing file when Source = file");
    require_entry(std::filesystem::is_regular_file(file_), entry_name("packing", "File"), file_,
                  "an existing file");
  }
  if (source_ == "random sequential addition")
    require_entry((box_size_.array() > 0).all() || (box_size_.array() == 0).all(),
                  entry_name("packing", "Box size"), box_size,
                  "positive extents, or 0 on every axis (a cube for Particles at Solid fraction)");
  require_entry(!(periodic_ && source_ == "deposition"), entry_name("packing", "Periodic"), "true",
                "false with Source = deposition (a heap on a floor)");
  require_entry(dim == 3 || depth_ == 0, entry_name("packing", "Depth"), std::to_string(depth_),
                "0 in 2D (the depth is the z extent of a 3D heap)");
}

template <int dim>
Packing<dim> PackingStage<dim>::make(RunContext<dim>& ctx) const {
  RandomStream random(ctx.seed, "packing");
  if (source_ == "deposition") {
    SequentialDepositionParameters p;
    p.sizes = sizes_;
    p.particles = particles_;
    p.width = width_;
    p.depth = depth_;
    p.trim_top = trim_top_;
    return sequential_deposition<dim>(p, random, ctx.reporter);
  }
  if (source_ == "random sequential addition") {
    RandomSequentialAdditionParameters p;
    p.sizes = sizes_;
    p.target_solid_fraction = solid_fraction_;
    p.max_particles = particles_;
    Box<dim> box;
    box.min.setZero();
    box.max = box_size_;
    if ((box_size_.array() == 0).all()) {
      // ⟨V⟩ = c ⟨d^dim⟩ with V = π d²/4 (2D) or π d³/6 (3D).
      const double mean_volume =
          (dim == 2 ? M_PI / 4 : M_PI / 6) * sizes_.mean_diameter_power(dim, dim);
      box.max.setConstant(std::pow(particles_ * mean_volume / solid_fraction_, 1.0 / dim));
    }
    box.periodic.fill(periodic_);
    return random_sequential_addition<dim>(box, p, random, ctx.reporter);
  }
  const std::string ext = std::filesystem::path(file_).extension().string();
  Packing<dim> packing;
  if (ext == ".h5" || ext == ".hdf5")
    packing = io::read_packing_h5<dim>(file_);
  else if (ext == ".dump" || ext == ".lammpstrj") {
    if constexpr (dim == 3)
      packing = io::read_lammps_dump(file_);
    else
      throw InputError(entry_name("packing", "File") + " = " + file_ +
                       ": a LAMMPS dump holds spheres; set Dimension = 3");
  } else
    packing = io::read_packing_csv<dim>(file_, std::nullopt);
  if (periodic_) packing.box.periodic.fill(true);
  const auto overlaps = find_overlaps(packing, overlap_tolerance_);
  ctx.summary.set("packing.overlapping_pairs", overlaps.overlapping_pairs);
  ctx.summary.set("packing.max_relative_overlap", overlaps.max_relative_overlap);
  if (overlaps.overlapping_pairs > 0) {
    const std::string text =
        file_ + ": " + std::to_string(overlaps.overlapping_pairs) +
        " overlapping pairs, the largest " + std::to_string(overlaps.max_relative_overlap) +
        " of the smaller radius (particles " + std::to_string(overlaps.worst_i) + " and " +
        std::to_string(overlaps.worst_j) + ")";
    require_input(allow_overlaps_,
                  text + "; set Allow overlaps = true in subsection Packing to accept them");
    ctx.reporter.message("packing", "warning: " + text);
  }
  return packing;
}

template <int dim>
void PackingStage<dim>::record(RunContext<dim>& ctx) const {
  const auto& packing = *ctx.packing;
  // Touching pairs: the contact network of a geometric packing (physics.md §1: z = 2C/N).
  std::size_t touching = 0;
  for (const auto& pair : near_pairs(packing, contact_tolerance_ * packing.min_radius())) {
    if (pair.gap <= contact_tolerance_ * std::min(packing.radius[pair.i], packing.radius[pair.j]))
      ++touching;
  }
  const double coordination = packing.size() ? 2.0 * touching / packing.size() : 0.0;
  ctx.summary.set("packing.source", source_);
  ctx.summary.set("packing.particles", packing.size());
  ctx.summary.set("packing.solid_fraction", packing.solid_fraction());
  ctx.summary.set("packing.touching_pairs", touching);
  ctx.summary.set("packing.coordination", coordination);
  ctx.summary.set("packing.d_min", 2 * packing.min_radius());
  ctx.summary.set("packing.d_max", 2 * packing.max_radius());
  std::vector<double> lo(packing.box.min.data(), packing.box.min.data() + dim);
  std::vector<double> hi(packing.box.max.data(), packing.box.max.data() + dim);
  ctx.summary.set("packing.box_min", lo);
  ctx.summary.set("packing.box_max", hi);
  ctx.reporter.message("packing", std::to_string(packing.size()) + " particles, solid fraction " +
                                      std::to_string(packing.solid_fraction()) + ", coordination " +
                                      std::to_string(coordination));
}

template <int dim>
void PackingStage<dim>::run(RunContext<dim>& ctx) const {
  ScopedTimer timer(ctx.timings, "packing");
  ctx.packing = make(ctx);
  record(ctx);
}

template class PackingStage<2>;
template class PackingStage<3>;

}  // namespace forcechain::app
