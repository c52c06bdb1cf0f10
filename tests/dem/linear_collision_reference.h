#pragma once
// The two-particle linear collision shared by the law test and the integrator test: its
// figures and the closed forms it is checked against.
#include <cmath>

#include "dem/normal_laws.h"

namespace forcechain::dem::test_reference {

struct LinearCollision {
  double k = 2e5, e = 0.9, ri = 1e-3, rj = 1.5e-3, mi = 2e-3, mj = 5e-3, v = 0.3;
  double m = mi * mj / (mi + mj);  // m*
  LinearNormal law = LinearNormal::from_restitution(k, e, m);
  double beta = law.damping() / (2 * m);
  double omega = std::sqrt(k / m - beta * beta);
  double tc = M_PI / omega;  // classical contact time of the linear ODE
  double dt = tc / 20000;

  // The law as used is cut at f_n = 0 (no tension): contact ends at ω t_f = π − α with
  // tan α = 2βω/(ω² − β²), and e_f = −e^{−β t_f}(cos ω t_f − (β/ω) sin ω t_f)
  // (Schwager & Pöschel 2007), a little above the classical e.
  double cut_contact_time() const { return law.cut_collision(m).contact_time; }
  double cut_restitution() const { return law.cut_collision(m).restitution; }
};

}  // namespace forcechain::dem::test_reference
