#pragma once
// The lattice's verification cases for `forcechain verify`: the patch test over the
// solver tolerance, the regular lattice's moduli over the sample size, and the homogeneous
// limit — the same boundary value problem on the lattice and on the continuum with the
// lattice's calibrated moduli — over the lattice spacing (bonded platens, a plate with a hole,
// a Brazilian disk; the unit cube between bonded platens in 3D), each row timed (the lattice's
// build and solve).
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "coupling/fem_verification.h"

namespace forcechain::coupling {

/// quick: the patch test, the moduli and the bonded platens on the regular lattice and the 3D
/// bonded platens at three spacings each (CI); otherwise finer series and the random-lattice,
/// plate and disk cases.
std::vector<VerificationCase> lem_verification_cases(
    bool quick, MPI_Comm comm, const std::function<void(const std::string&)>& progress);

}  // namespace forcechain::coupling
