#pragma once
// The heterogeneous case of `forcechain verify` (full suite, issue 5): a cemented packing's
// LEM against the continuum of the same particles and bridges (FEM/Domain = composite) as the
// lattice is refined, the continuum's mesh fixed. Runs the pipeline on generated scenes, so it
// lives in app/.
#include <mpi.h>

#include <functional>
#include <string>

#include "coupling/fem_verification.h"

namespace forcechain::app {

/// Rows at 8, 12 and 16 lattice nodes per minimum diameter; each run's directory is kept
/// under `output_dir`/composite-<nodes> (scene, summary.json, results.h5, VTK files).
coupling::VerificationCase composite_verification_case(
    const std::string& output_dir, MPI_Comm comm,
    const std::function<void(const std::string&)>& progress);

}  // namespace forcechain::app
