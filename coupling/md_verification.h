#pragma once
// The MD integrator's verification cases for `forcechain verify`: a two-sphere collision under
// the linear spring-dashpot, over the time step, against its closed form.
#include <functional>
#include <string>
#include <vector>

#include "coupling/fem_verification.h"

namespace forcechain::coupling {

std::vector<VerificationCase> md_verification_cases(
    bool quick, const std::function<void(const std::string&)>& progress);

}  // namespace forcechain::coupling
