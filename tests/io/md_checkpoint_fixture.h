#pragma once
// A small MD state written by hand, every field set to a value of its own, and the protocol
// state that goes with it: tests/io/data/md_checkpoint_v1_2d.h5 is this state as the version 1
// writer (forcechain before the checkpoint's groups) wrote it, with this protocol state.
#include <limits>

#include "core/md_state.h"
#include "io/md_checkpoint.h"

namespace forcechain::io::testing {

inline MdSnapshot<2> handmade_snapshot_2d() {
  MdSnapshot<2> s;
  auto& p = s.particles;
  p.add(Vec<2>(0.25, 0.5), 0.125, 0.3, 0.01, 0);
  p.add(Vec<2>(0.5, 0.75), 0.1, 0.2, 0.02, 1);
  p.add(Vec<2>(0.75, 0.0625), 0.15, 0.4, 0.03, 0);
  for (int i = 0; i < 3; ++i) {
    p.velocity[i] = Vec<2>(0.1 * (i + 1), -0.2 / (i + 1));
    p.force[i] = Vec<2>(-1.5 * i, 2.25 + i);
    p.angular_velocity[i] = AngularVec<2>(3.0 / (i + 7));
    p.torque[i] = AngularVec<2>(-0.0);
  }
  p.clamp = {-1, 1, -1};
  p.rotation_held = {0, 0, 1};
  s.box.min = Vec<2>(0, 0);
  s.box.max = Vec<2>(1, 1.0 / 3.0);
  s.box.periodic = {true, false};
  s.walls.resize(2);
  s.walls[0].name = "bottom";
  s.walls[0].point = Vec<2>(0, 0);
  s.walls[0].normal = Vec<2>(0, 1);
  s.walls[0].velocity = Vec<2>(0, 1e-3);
  s.walls[0].force = Vec<2>(0.5, -7.0);
  s.walls[0].contacts = 2;
  s.walls[1].name = "top";
  s.walls[1].point = Vec<2>(0, 1.0 / 3.0);
  s.walls[1].normal = Vec<2>(0, -1);
  s.walls[1].material = 1;
  s.velocity_gradient(0, 0) = -0.125;
  s.lees_edwards_offset = 0.0;
  auto& nb = s.neighbours;
  nb.pairs = {{0, 1, {0, 0}}, {0, 2, {-1, 0}}};
  nb.row_begin = {0, 2, 2, 2};
  nb.reference_positions = p.position;
  nb.reference_box = s.box;
  nb.reference_offset = 0.0;
  nb.reference_wrap = {1, 0};
  nb.built = true;
  nb.candidate_checks = 12;
  nb.builds = 3;
  nb.levels = 1;
  s.history.resize(2);
  s.history[0].tangential.spring = Vec<2>(1e-3, -2e-3);
  s.history[0].tangential.normal = Vec<2>(0.6, 0.8);
  s.history[0].tangential.sliding = true;
  s.history[1].rolling.moment = AngularVec<2>(5e-4);
  s.history[1].rolling.rolling = true;
  s.wall_history.assign(2, std::vector<ContactHistory<2>>(3));
  s.wall_history[1][1].tangential.spring = Vec<2>(-0.0, 0.0);  // non-default by its sign bit
  s.wall_history[0][2].tangential.sliding = true;
  MdContact<2> c;
  c.i = 0;
  c.j = 1;
  c.point = Vec<2>(0.375, 0.625);
  c.normal = Vec<2>(0.6, 0.8);
  c.branch = Vec<2>(0.25, 0.25);
  c.force.normal_force = 42.5;
  c.force.tangential_force = Vec<2>(-1.25, 0.5);
  c.force.rolling_moment = AngularVec<2>(0.0625);
  s.contacts = {c};
  s.wall_contact_force_sum = 9.75;
  s.wall_contact_count = 3;
  s.stress_moment << -1.5, 0.25, 0.25, -2.5;
  s.time = 0.1;
  s.steps = 1234;
  s.friction_enabled = false;
  s.interaction_states = {{}, {std::numeric_limits<double>::denorm_min(), -1e308, 0.1}};
  return s;
}

inline MdProtocolState handmade_protocol() {
  MdProtocolState state;
  state.protocol = "isotropic compaction";
  state.phase = "frictionless";
  state.scene = "set Dimension = 2\n";
  state.values = {{"protocol_index", 0}, {"protocol_steps", 1234}, {"protocol.phase", 0}};
  return state;
}

}  // namespace forcechain::io::testing
