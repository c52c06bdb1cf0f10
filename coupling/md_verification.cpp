#include "coupling/md_verification.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "dem/md_integrator.h"
#include "dem/normal_laws.h"

namespace forcechain::coupling {

namespace {

struct Collision {
  double restitution, contact_time;
  long steps;
};

// Two spheres (r 1 and 1.5 mm, m 2 and 5 g) meeting head-on at 0.3 m/s under k_n = 2e5 N/m
// and restitution e, through the whole MD step (neighbour list, material table, velocity
// Verlet): the measured restitution and contact time (whole steps of f_n > 0).
Collision collide(double e, double dt) {
  using namespace dem;
  const double k = 2e5, ri = 1e-3, rj = 1.5e-3, mi = 2e-3, mj = 5e-3, v = 0.3;
  Material material;
  material.normal_stiffness = k;
  material.restitution = e;
  material.friction = 0;
  MaterialTable table;
  table.add(material);
  ParticleState<3> state;
  state.add(Vec<3>::Zero(), ri, mi, particle_inertia<3>(mi, ri));
  state.add(Vec<3>((ri + rj + 5 * v * dt), 0, 0), rj, mj, particle_inertia<3>(mj, rj));
  state.velocity[0] = Vec<3>(0.6 * v, 0, 0);
  state.velocity[1] = Vec<3>(-0.4 * v, 0, 0);
  MdParameters<3> parameters;
  parameters.time_step = dt;
  parameters.allow_large_time_step = true;  // the series goes up to t_c/25
  MdSystem<3> md(state, Box<3>(), {}, table, parameters);
  long first = -1, last = -1, step = 0;
  for (; step < 100000000; ++step) {
    md.step();
    const bool loaded = !md.contacts().empty() && md.contacts()[0].force.normal_force > 0;
    if (loaded && first < 0) first = md.steps();
    if (!loaded && first >= 0) {
      last = md.steps();
      break;
    }
  }
  while (!md.contacts().empty()) md.step();
  const auto& s = md.particles();
  return {(s.velocity[1] - s.velocity[0])[0] / v, (last - first) * dt, md.steps()};
}

}  // namespace

std::vector<VerificationCase> md_verification_cases(
    bool quick, const std::function<void(const std::string&)>& progress) {
  std::vector<VerificationCase> cases;
  const double k = 2e5, m = 2e-3 * 5e-3 / (2e-3 + 5e-3);
  for (const double e : {1.0, 0.5}) {
    const auto closed = dem::LinearNormal::from_restitution(k, e, m).cut_collision(m);
    VerificationCase c;
    c.name = e == 1 ? "md-collision-elastic" : "md-collision-damped";
    c.description = std::string("two spheres meeting head-on under the linear spring-dashpot") +
                    (e == 1 ? " without damping" : " with e = 0.5") +
                    ", through the MD step, over the time step dt = t_c/n";
    c.parameter = "time step";
    c.error = "|e_measured/e_f − 1| against the cut law's closed form (Schwager & Pöschel)";
    c.second_error = "|t_c/t_f − 1|, t_c counted in whole steps";
    c.expected_rate = 0;  // no order is claimed; measured: 3 without damping, 1 with it
    for (int n : {25, 50, 100, 200, 400, 800, 1600}) {
      if (quick && n > 400) break;
      const double dt = closed.contact_time / n;
      // Timed over 20 repetitions (one collision takes microseconds), reported per collision.
      const auto start = std::chrono::steady_clock::now();
      Collision r{};
      for (int repeat = 0; repeat < 20; ++repeat) r = collide(e, dt);
      VerificationRow row;
      row.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 20;
      row.parameter = dt;
      row.cell_size = dt;
      row.dofs = 2;
      row.iterations = static_cast<int>(r.steps);
      row.error = std::abs(r.restitution / closed.restitution - 1);
      row.stress_error = std::abs(r.contact_time / closed.contact_time - 1);  // t_c error
      c.rows.push_back(row);
      std::ostringstream line;
      line << c.name << ": dt = t_c/" << n << ", restitution error " << row.error
           << ", contact time error " << row.stress_error;
      progress(line.str());
    }
    finish_case(c);
    cases.push_back(c);
  }
  return cases;
}

}  // namespace forcechain::coupling
