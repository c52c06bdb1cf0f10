#pragma once
// The pieces of a granular stage (md; cd reuses them) as functions each stage calls with its
// own system: the sample from the packing or a checkpoint (crop, platen particles, walls), the
// pair interactions (cohesive bonds, capillary bridges), the protocol loop with its
// checkpoints, progress lines and summary, and the export of the final state to the stages
// after it. Summary keys are "<stage>.…" (design.md: summary.json), messages name the stage.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/run_context.h"
#include "core/md_state.h"
#include "dem/materials.h"
#include "dem/md_bonds.h"
#include "dem/md_protocols.h"
#include "io/md_checkpoint.h"

namespace forcechain::app {

/// The sample's boundary as the scene gives it (md_stage.cpp: Boundary, Crop margin).
struct SampleSpec {
  std::string stage;     // "md", "cd"
  std::string boundary;  // "periodic" or "walls"
  double crop_margin = 0;
  bool periodic() const { return boundary == "periodic"; }
};

/// What a system is built from.
template <int dim>
struct GranularStart {
  ParticleState<dim> particles;
  Box<dim> box;
  std::vector<PlaneWall<dim>> walls;
  /// Crop margin: the packing as given and, per particle of the sample, its index there.
  std::optional<Packing<dim>> original_packing;
  std::vector<int> original_index;
};

/// The particles, box and walls of the sample: from a checkpoint (`restart`: its particles and
/// cell), or from the run's packing (one material, `materials`' first), cropped to the LEM's
/// sample with Crop margin (particles across its bottom and top faces clamped to the walls
/// there), with 2·dim walls enclosing every particle unless periodic. InputError for a packing
/// missing or periodic where it must not be (or the reverse), or a crop that leaves nothing.
template <int dim>
GranularStart<dim> prepare_sample(const RunContext<dim>& ctx, const SampleSpec& spec,
                                  const dem::MaterialTable& materials,
                                  const ParticleState<dim>* restart_particles = nullptr,
                                  const CellState<dim>* restart_cell = nullptr);

/// "<stage>.platen_particles.<wall>" per wall holding clamped particles, and a message.
template <int dim>
void report_platens(RunContext<dim>& ctx, const SampleSpec& spec,
                    const dem::GranularSystem<dim>& system);

/// The pair interactions of a scene (physics.md §3 cohesive bonds, §5 capillary bridges).
struct InteractionSpec {
  bool bonds = false;
  dem::BondLaw bond_law;  // bending stiffness 0: k_n R*² with R* the mean
  double bond_formation_tolerance = 0;
  double water_content = 0;  // > 0: capillary bridges
  double surface_tension = 0, contact_angle = 0;
  double capillary_reach = 0;  // in mean diameters
};

/// Builds the interactions for the system's particles and hands each to `add` (which adds it
/// to the system before the next is built): the bonds of every pair within the formation
/// tolerance, or with `restart_states` those of the run that wrote the checkpoint
/// `restart_path`; the bridges with the liquid of the water content ("<stage>.liquid_volume").
template <int dim>
void add_interactions(RunContext<dim>& ctx, const std::string& stage, const InteractionSpec& spec,
                      const dem::GranularSystem<dim>& system,
                      const std::function<void(std::unique_ptr<dem::MdInteraction<dim>>)>& add,
                      const std::vector<std::vector<double>>* restart_states = nullptr,
                      const std::string& restart_path = "");

/// Where a restarted run resumes: the protocol, the steps it had run, its state.
struct ResumePoint {
  std::size_t protocol = 0;
  long steps = 0;
  std::map<std::string, double> state;
};
/// From a checkpoint's protocol state (InputError when it names no position or another
/// protocol than the scene's at that place).
ResumePoint resume_point(const io::MdProtocolState& saved,
                         const std::vector<std::string>& protocols, const std::string& stage,
                         const std::string& restart_path);

/// The protocol loop of a stage (run_protocols).
template <int dim>
struct ProtocolLoop {
  std::string stage;
  std::vector<std::string> protocols;  // the scene's names, in order
  std::function<std::unique_ptr<dem::MdProtocol<dim>>(std::size_t)> make_protocol;
  dem::QuasistaticControl control;
  long output_interval = 0;      // steps between write_output calls (0: none)
  long checkpoint_interval = 0;  // steps between checkpoints, also at each protocol's end
  bool allow_unconverged = false;
  double friction = 0;  // μ of the particles: the phases' records, when friction was on
  /// The method's checkpoint of its system with this protocol state (root rank only).
  std::function<void(const io::MdProtocolState&, const std::vector<PhaseContactNetwork<dim>>&)>
      write_checkpoint;
  /// The method's output series at the current step (may be empty).
  std::function<void()> write_output;
};

/// Runs the protocols from `resume` on (run_protocol), under timers "<stage>.<protocol>",
/// with checkpoints, progress lines, the network at the end of each phase (appended to
/// `phases`) and the summary keys "<stage>.protocols.<k>.*". Returns whether every protocol
/// met its stop criterion; NumericalError (with the figures and where the kinetic energy sits)
/// for one that did not, unless allow_unconverged.
template <int dim>
bool run_protocols(RunContext<dim>& ctx, dem::GranularSample<dim>& sample,
                   const ProtocolLoop<dim>& loop, const ResumePoint& resume,
                   std::vector<PhaseContactNetwork<dim>>& phases);

/// The final figures "<stage>.solid_fraction", pressure, stress, ..., the walls' normal forces
/// (a wall box) and "<stage>.converged".
template <int dim>
void record_final_figures(Summary& summary, const std::string& stage,
                          const dem::GranularSample<dim>& sample, double pressure_scale,
                          bool converged);

/// The final state for the stages after this one: the packing (centres wrapped into the cell;
/// a wall box's box between its walls) and the contact network "<stage>" with its phases.
/// With a cropped sample and an LEM network in the run, both go back to the whole packing's
/// numbering (the packing keeps every particle, those the sample moved at their final
/// positions). Summary: "<stage>.contacts", "<stage>.phases.<k>.*".
template <int dim>
void export_final_state(RunContext<dim>& ctx, const std::string& stage,
                        const dem::GranularSample<dim>& sample, const GranularStart<dim>& start,
                        std::vector<PhaseContactNetwork<dim>> phases);

}  // namespace forcechain::app
