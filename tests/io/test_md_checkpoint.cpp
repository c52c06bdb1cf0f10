// MD checkpoints (io/md_checkpoint): a run split in two by a checkpoint equals the unsplit
// run bit for bit (serial), in 2D and 3D, with walls, friction and rolling resistance, a
// compressing periodic cell and a Lees–Edwards shear cell; every field of a snapshot
// survives the round trip through the file; files that are not checkpoints are refused.
#include "io/md_checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "dem/md_integrator.h"
#include "io/results_file.h"
#include "md_checkpoint_fixture.h"
#include "test_util.h"

namespace forcechain::io {
namespace {

using dem::AngularVec;
using dem::MdSnapshot;
using dem::MdSystem;

using MdCheckpointTest = testing::ScratchDir;

// ---------------------------------------------------------------------------------------
// Exact comparison of every field of two snapshots: == on each double and the same sign bit
// (so −0.0 against 0.0 is a difference), == on the integers and flags.

void expect_same(double a, double b, const std::string& what) {
  EXPECT_EQ(a, b) << what;
  EXPECT_EQ(std::signbit(a), std::signbit(b)) << what << ": " << a << " vs " << b;
}

template <class Derived>
void expect_same(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b,
                 const std::string& what) {
  for (Eigen::Index k = 0; k < a.size(); ++k)
    expect_same(a.derived().data()[k], b.derived().data()[k], what + "[" + std::to_string(k) + "]");
}

template <int dim>
void expect_same(const Box<dim>& a, const Box<dim>& b, const std::string& what) {
  expect_same(a.min, b.min, what + ".min");
  expect_same(a.max, b.max, what + ".max");
  EXPECT_EQ(a.periodic, b.periodic) << what;
}

template <int dim>
void expect_same(const dem::ContactHistory<dim>& a, const dem::ContactHistory<dim>& b,
                 const std::string& what) {
  expect_same(a.tangential.spring, b.tangential.spring, what + " spring");
  expect_same(a.tangential.normal, b.tangential.normal, what + " normal");
  EXPECT_EQ(a.tangential.sliding, b.tangential.sliding) << what;
  expect_same(a.rolling.moment, b.rolling.moment, what + " rolling moment");
  EXPECT_EQ(a.rolling.rolling, b.rolling.rolling) << what;
}

template <class T>
void expect_same(const std::vector<T>& a, const std::vector<T>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if constexpr (std::is_arithmetic_v<T>) {
      if constexpr (std::is_floating_point_v<T>)
        expect_same(a[k], b[k], what + " " + std::to_string(k));
      else
        EXPECT_EQ(a[k], b[k]) << what << " " << k;
    } else {
      expect_same(a[k], b[k], what + " " + std::to_string(k));
    }
  }
}

template <int dim>
void expect_same_snapshot(const MdSnapshot<dim>& a, const MdSnapshot<dim>& b) {
  const auto& p = a.particles;
  const auto& q = b.particles;
  expect_same(p.position, q.position, "position");
  expect_same(p.velocity, q.velocity, "velocity");
  expect_same(p.force, q.force, "force");
  expect_same(p.angular_velocity, q.angular_velocity, "angular_velocity");
  expect_same(p.torque, q.torque, "torque");
  expect_same(p.radius, q.radius, "radius");
  expect_same(p.mass, q.mass, "mass");
  expect_same(p.inertia, q.inertia, "inertia");
  expect_same(p.material, q.material, "material");
  expect_same(p.clamp, q.clamp, "clamp");
  expect_same(p.rotation_held, q.rotation_held, "rotation_held");
  expect_same(a.box, b.box, "box");

  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    const auto &w = a.walls[k], &v = b.walls[k];
    const std::string what = "wall " + std::to_string(k);
    EXPECT_EQ(w.name, v.name);
    expect_same(w.point, v.point, what + " point");
    expect_same(w.normal, v.normal, what + " normal");
    expect_same(w.velocity, v.velocity, what + " velocity");
    EXPECT_EQ(w.material, v.material) << what;
    expect_same(w.force, v.force, what + " force");
    EXPECT_EQ(w.contacts, v.contacts) << what;
  }

  const auto &n = a.neighbours, &m = b.neighbours;
  ASSERT_EQ(n.pairs.size(), m.pairs.size());
  for (std::size_t k = 0; k < n.pairs.size(); ++k) {
    EXPECT_EQ(n.pairs[k].i, m.pairs[k].i) << "pair " << k;
    EXPECT_EQ(n.pairs[k].j, m.pairs[k].j) << "pair " << k;
    EXPECT_EQ(n.pairs[k].image, m.pairs[k].image) << "pair " << k;
  }
  expect_same(n.row_begin, m.row_begin, "row_begin");
  expect_same(n.reference_positions, m.reference_positions, "reference_positions");
  expect_same(n.reference_box, m.reference_box, "reference_box");
  expect_same(n.reference_offset, m.reference_offset, "reference_offset");
  EXPECT_EQ(n.reference_wrap, m.reference_wrap);
  EXPECT_EQ(n.built, m.built);
  EXPECT_EQ(n.candidate_checks, m.candidate_checks);
  EXPECT_EQ(n.builds, m.builds);
  EXPECT_EQ(n.levels, m.levels);

  expect_same(a.history, b.history, "contact history");
  ASSERT_EQ(a.wall_history.size(), b.wall_history.size());
  for (std::size_t k = 0; k < a.wall_history.size(); ++k)
    expect_same(a.wall_history[k], b.wall_history[k], "wall " + std::to_string(k) + " history");

  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto &c = a.contacts[k], &d = b.contacts[k];
    const std::string what = "contact " + std::to_string(k);
    EXPECT_EQ(c.i, d.i) << what;
    EXPECT_EQ(c.j, d.j) << what;
    expect_same(c.point, d.point, what + " point");
    expect_same(c.normal, d.normal, what + " normal");
    expect_same(c.branch, d.branch, what + " branch");
    expect_same(c.force.normal_force, d.force.normal_force, what + " normal force");
    expect_same(c.force.tangential_force, d.force.tangential_force, what + " tangential force");
    expect_same(c.force.rolling_moment, d.force.rolling_moment, what + " rolling moment");
  }
  expect_same(a.wall_contact_force_sum, b.wall_contact_force_sum, "wall_contact_force_sum");
  EXPECT_EQ(a.wall_contact_count, b.wall_contact_count);
  expect_same(a.stress_moment, b.stress_moment, "stress_moment");
  expect_same(a.velocity_gradient, b.velocity_gradient, "velocity_gradient");
  expect_same(a.lees_edwards_offset, b.lees_edwards_offset, "lees_edwards_offset");
  expect_same(a.time, b.time, "time");
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.friction_enabled, b.friction_enabled);
  ASSERT_EQ(a.interaction_states.size(), b.interaction_states.size());
  for (std::size_t k = 0; k < a.interaction_states.size(); ++k)
    expect_same(a.interaction_states[k], b.interaction_states[k],
                "interaction " + std::to_string(k));
}

// ---------------------------------------------------------------------------------------
// Test systems.

/// A viscoelastic link (Maxwell element) between pairs of particles: a spring of stiffness k
/// whose rest length relaxes towards the current length with time constant τ. Its rest
/// lengths are its state: a restart that lost them would change the forces.
template <int dim>
class MaxwellLinks : public dem::MdInteraction<dim> {
 public:
  MaxwellLinks(std::vector<std::pair<int, int>> pairs, std::vector<double> rest, double k,
               double tau)
      : pairs_(std::move(pairs)), rest_(std::move(rest)), k_(k), tau_(tau) {}
  std::string name() const override { return "maxwell_links"; }
  Mat<dim> add_forces(const dem::MdView<dim>& view, std::vector<Vec<dim>>& force,
                      std::vector<AngularVec<dim>>& torque) override {
    Mat<dim> moment = Mat<dim>::Zero();
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const auto [i, j] = pairs_[k];
      const Vec<dim> b = dem::nearest_image_branch<dim>(view.position[i], view.position[j],
                                                        view.box, view.lees_edwards_offset);
      const double length = b.norm();
      const Vec<dim> f = k_ * (length - rest_[k]) / length * b;  // on i, towards j if stretched
      force[i] += f;
      force[j] -= f;
      moment += f * b.transpose();
      if (view.dt > 0) rest_[k] += view.dt / tau_ * (length - rest_[k]);
    }
    return moment;
  }
  std::vector<double> state() const override { return rest_; }
  void set_state(const std::vector<double>& state) override {
    require_input(state.size() == rest_.size(), "maxwell_links: wrong state size");
    rest_ = state;
  }

 private:
  std::vector<std::pair<int, int>> pairs_;
  std::vector<double> rest_;
  double k_, tau_;
};

template <int dim>
Vec<dim> nearest_image(Vec<dim> d, const Box<dim>& box) {
  for (int a = 0; a < dim; ++a)
    if (box.periodic[a]) d[a] -= box.extent()[a] * std::round(d[a] / box.extent()[a]);
  return d;
}

/// A loose random packing: n particles, radii uniform in [r_min, r_max], placed one by one at
/// random where they overlap nothing (nearest image on periodic axes, inside the box on the
/// others), with random velocities up to `speed` and spins.
template <int dim>
dem::ParticleState<dim> loose_packing(const Box<dim>& box, int n, double r_min, double r_max,
                                      double speed, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  dem::ParticleState<dim> s;
  while (static_cast<int>(s.size()) < n) {
    const double r = r_min + (r_max - r_min) * unit(random);
    Vec<dim> c;
    for (int a = 0; a < dim; ++a) {
      const double margin = box.periodic[a] ? 0 : r;
      c[a] = box.min[a] + margin + (box.extent()[a] - 2 * margin) * unit(random);
    }
    bool free = true;
    for (std::size_t i = 0; i < s.size() && free; ++i)
      free = nearest_image<dim>(c - s.position[i], box).norm() > r + s.radius[i];
    if (!free) continue;
    const double m = dem::particle_mass<dim>(2500, r);
    const int i = s.add(c, r, m, dem::particle_inertia<dim>(m, r));
    for (int a = 0; a < dim; ++a) s.velocity[i][a] = speed * (2 * unit(random) - 1);
    for (int a = 0; a < dem::angular_dim<dim>; ++a)
      s.angular_velocity[i][a] = speed / r * (unit(random) - 0.5);
  }
  return s;
}

dem::MaterialTable materials(double rolling_friction) {
  dem::Material material;
  material.normal_stiffness = 1e5;
  material.restitution = 0.7;
  material.friction = 0.4;
  material.rolling_friction = rolling_friction;
  dem::WallMaterial wall;
  wall.restitution = 0.7;
  wall.friction = 0.4;
  wall.rolling_friction = rolling_friction;
  dem::MaterialTable table;
  table.add(material);
  table.add_wall(wall);
  return table;
}

/// 2D: x periodic, a floor moving up and a lid moving down, gravity, μ = 0.4, μ_r = 0.1, two
/// Maxwell links and a particle clamped to each wall.
std::unique_ptr<MdSystem<2>> walls_2d() {
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(1, 1);
  box.periodic = {true, false};
  auto particles = loose_packing<2>(box, 40, 0.04, 0.06, 0.5, 11);
  particles.clamp.assign(particles.size(), -1);  // two platen particles
  particles.clamp[5] = 0;
  particles.clamp[6] = 1;
  dem::MdParameters<2> parameters;
  parameters.gravity = Vec<2>(0, -9.81);
  std::vector<dem::PlaneWall<2>> walls{
      dem::make_wall<2>("bottom", Vec<2>(0, 0), Vec<2>(0, 1), 0, Vec<2>(0, 0.05)),
      dem::make_wall<2>("top \"lid\"", Vec<2>(0, 1), Vec<2>(0, -1), 0, Vec<2>(0, -0.3))};
  auto md = std::make_unique<MdSystem<2>>(particles, box, walls, materials(0.1), parameters);
  std::vector<std::pair<int, int>> links{{0, 1}, {2, 3}};
  std::vector<double> rest;
  for (const auto& [i, j] : links)
    rest.push_back(0.8 *
                   nearest_image<2>(particles.position[j] - particles.position[i], box).norm());
  md->add_interaction(std::make_unique<MaxwellLinks<2>>(links, rest, 2e3, 0.05));
  md->refresh_forces();
  return md;
}

/// 3D: fully periodic cell compressed by a diagonal velocity gradient, μ = 0.4.
std::unique_ptr<MdSystem<3>> compressed_3d() {
  Box<3> box;
  box.min = Vec<3>(0, 0, 0);
  box.max = Vec<3>(0.5, 0.5, 0.5);
  box.periodic = {true, true, true};
  auto particles = loose_packing<3>(box, 60, 0.04, 0.06, 1.0, 12);
  auto md = std::make_unique<MdSystem<3>>(particles, box, std::vector<dem::PlaneWall<3>>{},
                                          materials(0), dem::MdParameters<3>{});
  md->set_velocity_gradient(Vec<3>(-2, -1.5, -1).asDiagonal());
  return md;
}

/// 2D: fully periodic cell under Lees–Edwards simple shear γ̇ = L(0, 1) = 2/s, μ = 0.4,
/// μ_r = 0.1.
std::unique_ptr<MdSystem<2>> sheared_2d() {
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(1, 1);
  box.periodic = {true, true};
  auto particles = loose_packing<2>(box, 55, 0.04, 0.06, 0.3, 13);
  auto md = std::make_unique<MdSystem<2>>(particles, box, std::vector<dem::PlaneWall<2>>{},
                                          materials(0.1), dem::MdParameters<2>{});
  Mat<2> L = Mat<2>::Zero();
  L(0, 1) = 2;
  md->set_velocity_gradient(L);
  return md;
}

template <int dim>
std::size_t springs_loaded(const MdSnapshot<dim>& s) {
  std::size_t loaded = 0;
  for (const auto& h : s.history) loaded += h.tangential.spring.norm() > 0;
  return loaded;
}

MdProtocolState some_protocol() {
  MdProtocolState protocol;
  protocol.protocol = "triaxial";
  protocol.phase = "shear";
  protocol.values = {{"servo.velocity", -1.25e-3}, {"target_pressure", 1e5}, {"phase", 2}};
  protocol.scene = "subsection md\n  set Protocol = triaxial\nend\n";
  return protocol;
}

/// Runs the case A + B steps straight, and A steps, checkpoint, a freshly built system
/// restored from the file, B steps; the two end states must be identical. With rolling
/// resistance the split also has to cut through loaded rolling springs.
template <int dim>
void split_run_equals_straight_run(const std::function<std::unique_ptr<MdSystem<dim>>()>& make,
                                   long a, long b, bool rolling_resistance,
                                   const std::string& path) {
  auto straight = make();
  const std::size_t initial_builds = straight->neighbour_list().builds();
  straight->run(a);
  const MdSnapshot<dim> at_split = straight->snapshot();
  straight->run(b);
  // The split must be a hard one: the list rebuilt on both sides, springs loaded across it.
  ASSERT_GT(at_split.neighbours.builds, initial_builds);
  ASSERT_GT(straight->neighbour_list().builds(), at_split.neighbours.builds);
  ASSERT_GT(springs_loaded(at_split), 0u);
  ASSERT_GT(at_split.contacts.size(), 0u);
  if (rolling_resistance) {
    std::size_t rolling = 0;
    for (const auto& h : at_split.history) rolling += h.rolling.moment.norm() > 0;
    ASSERT_GT(rolling, 0u);
  }
  auto first = make();
  first->run(a);
  write_md_checkpoint<dim>(path, first->snapshot(), some_protocol());
  first.reset();
  ASSERT_FALSE(std::filesystem::exists(partial_path(path)));

  auto second = make();
  const MdCheckpoint<dim> checkpoint = read_md_checkpoint<dim>(path);
  expect_same_snapshot(at_split, checkpoint.snapshot);
  second->restore(checkpoint.snapshot);
  second->run(b);
  expect_same_snapshot(straight->snapshot(), second->snapshot());
  EXPECT_EQ(second->steps(), a + b);
}

TEST_F(MdCheckpointTest, SplitRunEqualsStraightRun2dWalls) {
  auto make = [] { return walls_2d(); };
  {
    // The walls (particles resting on the floor) and the links carry state across the split.
    auto md = make();
    md->run(500);
    const auto s = md->snapshot();
    std::size_t touching = 0;
    for (const auto& wall : s.wall_history)
      for (const auto& h : wall) touching += h.tangential.spring.norm() > 0;
    EXPECT_GT(touching, 0u);
    EXPECT_NE(s.interaction_states[0][0], make()->snapshot().interaction_states[0][0]);
  }
  split_run_equals_straight_run<2>(make, 500, 300, true, file("walls_2d.h5"));
}

TEST_F(MdCheckpointTest, SplitRunEqualsStraightRun3dCompressedPeriodicCell) {
  split_run_equals_straight_run<3>([] { return compressed_3d(); }, 300, 300, false,
                                   file("compressed_3d.h5"));
}

TEST_F(MdCheckpointTest, SplitRunEqualsStraightRun2dLeesEdwardsShear) {
  auto make = [] { return sheared_2d(); };
  {
    auto md = make();
    md->run(300);
    EXPECT_GT(std::abs(md->lees_edwards_offset()), 0.0);
  }
  split_run_equals_straight_run<2>(make, 300, 300, true, file("sheared_2d.h5"));
}

// A split in a frictionless phase (the compaction protocol) that is switched to friction
// after the restart.
TEST_F(MdCheckpointTest, SplitRunEqualsStraightRunAcrossFrictionSwitch) {
  auto straight = compressed_3d();
  straight->set_friction_enabled(false);
  straight->run(200);
  straight->set_friction_enabled(true);
  straight->run(200);

  auto first = compressed_3d();
  first->set_friction_enabled(false);
  first->run(200);
  write_md_checkpoint<3>(file("c.h5"), first->snapshot(), {});
  auto second = compressed_3d();  // friction on, as built
  second->restore(read_md_checkpoint<3>(file("c.h5")).snapshot);
  EXPECT_FALSE(second->friction_enabled());
  second->set_friction_enabled(true);
  second->run(200);
  expect_same_snapshot(straight->snapshot(), second->snapshot());
}

// ---------------------------------------------------------------------------------------
// Round trip of every field.

TEST_F(MdCheckpointTest, RoundTripKeepsEveryFieldAndTheProtocol2d) {
  auto md = walls_2d();
  md->run(250);
  MdSnapshot<2> s = md->snapshot();
  // Values a run rarely makes: flags off, negative zero, NaN-free extremes, ragged states.
  s.friction_enabled = false;
  s.wall_history[1][5].tangential.spring = Vec<2>(-0.0, 0.0);  // non-default by its sign bit
  s.wall_history[0][7].rolling.rolling = true;
  s.wall_history[0][8].tangential.sliding = true;
  s.interaction_states.push_back({});
  s.interaction_states.push_back({std::numeric_limits<double>::denorm_min(), -1e308, 0.1});
  s.lees_edwards_offset = 1.0 / 3.0;
  s.neighbours.candidate_checks = (std::size_t{1} << 40) + 3;
  MdProtocolState protocol = some_protocol();
  protocol.values["negative_zero"] = -0.0;
  // A long strain series, as the protocols store it, and a long scene.
  for (int k = 0; k < 4000; ++k)
    protocol.values["series." + std::to_string(k) + ".strain"] = 1e-4 * k / 3;
  for (int k = 0; k < 2000; ++k) protocol.scene += "  set Entry" + std::to_string(k) + " = 1\n";

  const std::string path = file("round_trip.h5");
  write_md_checkpoint<2>(path, s, protocol);
  const MdCheckpoint<2> back = read_md_checkpoint<2>(path);
  expect_same_snapshot(s, back.snapshot);
  EXPECT_EQ(back.protocol.protocol, protocol.protocol);
  EXPECT_EQ(back.protocol.phase, protocol.phase);
  EXPECT_EQ(back.protocol.scene, protocol.scene);
  ASSERT_EQ(back.protocol.values.size(), protocol.values.size());
  for (const auto& [key, value] : protocol.values) {
    ASSERT_TRUE(back.protocol.values.count(key)) << key;
    expect_same(back.protocol.values.at(key), value, key);
  }

  // The file is what h5py users see: the format attributes and the documented datasets, the
  // particles, the cell and walls and MD's contact state in groups of their own.
  const H5File h5 = H5File::open_read(path);
  EXPECT_EQ(h5.read_string_attribute("/", "format"), "forcechain-md-checkpoint");
  EXPECT_EQ(h5.read_integer_attribute("/", "version"), std::vector<long long>{2});
  EXPECT_EQ(h5.read_integer_attribute("/", "dim"), std::vector<long long>{2});
  const auto position = h5.read<double>("/particles/position");
  EXPECT_EQ(position.shape, (std::vector<std::size_t>{s.particles.size(), 2}));
  EXPECT_EQ(position.units, "m");
  EXPECT_EQ(h5.read<double>("/particles/angular_velocity").shape,
            std::vector<std::size_t>{s.particles.size()});
  EXPECT_EQ(h5.read<double>("/cell/walls/point").shape,
            (std::vector<std::size_t>{s.walls.size(), 2}));
  EXPECT_EQ(h5.read_double_attribute("/cell", "lees_edwards_offset"),
            std::vector<double>{s.lees_edwards_offset});
  EXPECT_EQ(h5.read<double>("/cell/velocity_gradient").shape, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(h5.read_string_attribute("/contact_state", "method"), "md");
  EXPECT_EQ(h5.read<int>("/contact_state/neighbours/i").shape,
            std::vector<std::size_t>{s.neighbours.pairs.size()});
  EXPECT_EQ(h5.read<double>("/contact_state/contact_history/tangential_spring").shape,
            (std::vector<std::size_t>{s.history.size(), 2}));
  EXPECT_FALSE(h5.exists("/neighbours"));
}

TEST_F(MdCheckpointTest, RoundTripKeepsEveryField3dAndEmptyProtocol) {
  auto md = compressed_3d();
  md->run(150);
  const MdSnapshot<3> s = md->snapshot();
  write_md_checkpoint<3>(file("c.h5"), s, {});
  const MdCheckpoint<3> back = read_md_checkpoint<3>(file("c.h5"));
  expect_same_snapshot(s, back.snapshot);
  EXPECT_TRUE(back.protocol.values.empty());
  EXPECT_EQ(back.protocol.protocol, "");
  EXPECT_EQ(back.protocol.scene, "");
}

// The networks at the end of the protocol phases run so far go with the checkpoint, so that a
// restarted run still has them; a checkpoint written without any reads back none.
TEST_F(MdCheckpointTest, RoundTripKeepsThePhaseNetworks) {
  auto md = compressed_3d();
  md->run(150);
  std::vector<PhaseContactNetwork<3>> phases(2);
  phases[0].protocol = "isotropic compaction";
  phases[0].protocol_index = 0;
  phases[0].phase = "frictionless";
  phases[0].friction = 0;
  phases[0].steps = 150;
  phases[0].solid_fraction = 0.6;
  phases[0].pressure = 1.0 / 3.0;
  phases[0].network = md->contact_network();
  ASSERT_GT(phases[0].network.size(), 0u);
  md->run(10);
  phases[1].protocol = "relaxation";
  phases[1].protocol_index = 1;
  phases[1].phase = "frictional";
  phases[1].friction = 0.4;
  phases[1].converged = false;
  phases[1].steps = 160;
  phases[1].pressure = -0.0;
  phases[1].network = md->contact_network();
  phases[1].network.kind.back() = ContactKind::capillary_bridge;
  phases[1].network.tangential_force.front() = Vec<3>(-0.0, 1e-300, -2.5);

  write_md_checkpoint<3>(file("c.h5"), md->snapshot(), some_protocol(), phases);
  const auto back = read_md_checkpoint<3>(file("c.h5")).phases;
  ASSERT_EQ(back.size(), phases.size());
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const auto &a = phases[k], &b = back[k];
    const std::string what = "phase " + std::to_string(k);
    EXPECT_EQ(a.protocol, b.protocol) << what;
    EXPECT_EQ(a.protocol_index, b.protocol_index) << what;
    EXPECT_EQ(a.phase, b.phase) << what;
    expect_same(a.friction, b.friction, what + " friction");
    EXPECT_EQ(a.converged, b.converged) << what;
    EXPECT_EQ(a.steps, b.steps) << what;
    expect_same(a.solid_fraction, b.solid_fraction, what + " solid fraction");
    expect_same(a.pressure, b.pressure, what + " pressure");
    EXPECT_EQ(b.network.method, "md") << what;
    ASSERT_EQ(a.network.size(), b.network.size()) << what;
    for (std::size_t c = 0; c < a.network.size(); ++c) {
      EXPECT_EQ(a.network.pairs[c], b.network.pairs[c]) << what;
      EXPECT_EQ(a.network.kind[c], b.network.kind[c]) << what;
      expect_same(a.network.normal_force[c], b.network.normal_force[c], what + " f_n");
      expect_same(a.network.point[c], b.network.point[c], what + " point");
      expect_same(a.network.normal[c], b.network.normal[c], what + " normal");
      expect_same(a.network.branch[c], b.network.branch[c], what + " branch");
      expect_same(a.network.tangential_force[c], b.network.tangential_force[c], what + " f_t");
    }
  }
  write_md_checkpoint<3>(file("none.h5"), md->snapshot(), some_protocol());
  EXPECT_TRUE(read_md_checkpoint<3>(file("none.h5")).phases.empty());
}

TEST_F(MdCheckpointTest, EmptySystemRoundTrips) {
  // No particles at all (and no walls, pairs, contacts, interactions): every dataset empty.
  MdSnapshot<3> s;
  s.time = 2.5;
  s.steps = 7;
  write_md_checkpoint<3>(file("empty.h5"), s, {});
  expect_same_snapshot(s, read_md_checkpoint<3>(file("empty.h5")).snapshot);
}

// The final state in results.h5: the same layout under a group, next to the other groups.
TEST_F(MdCheckpointTest, SnapshotUnderAGroupOfAResultsFile) {
  auto md = sheared_2d();
  md->run(100);
  const MdSnapshot<2> s = md->snapshot();
  Packing<2> packing;
  packing.box = s.box;
  packing.center = s.particles.position;
  packing.radius = s.particles.radius;
  ResultsView<2> view;
  view.packing = &packing;
  const auto network = md->contact_network();
  view.contacts["md"] = &network;
  view.write_extra.push_back([&](H5File& f) { write_md_snapshot<2>(f, s, "/md"); });
  write_results<2>(file("results.h5"), view);
  const H5File h5 = H5File::open_read(file("results.h5"));
  expect_same_snapshot(s, read_md_snapshot<2>(h5, "/md"));
  EXPECT_TRUE(h5.exists("/contacts/md/normal_force"));
}

// ---------------------------------------------------------------------------------------
// Errors.

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return "";
}

TEST_F(MdCheckpointTest, MissingFileIsAnInputErrorNamingIt) {
  const std::string path = file("nothing_here.h5");
  const std::string message = input_error_of([&] { read_md_checkpoint<2>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, TextFileIsNotACheckpoint) {
  write_text("checkpoint.h5", "step 100\npositions ...\n");
  const std::string path = file("checkpoint.h5");
  const std::string message = input_error_of([&] { read_md_checkpoint<2>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not an HDF5 file"), std::string::npos) << message;
  EXPECT_NE(message.find("MD checkpoint"), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, ResultsFileIsNotACheckpoint) {
  Packing<2> packing;
  packing.add(Vec<2>(0.5, 0.5), 0.1);
  ResultsView<2> view;
  view.packing = &packing;
  const std::string path = file("results.h5");
  write_results<2>(path, view);
  const std::string message = input_error_of([&] { read_md_checkpoint<2>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not an MD checkpoint"), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, WrongDimensionIsAnInputError) {
  auto md = walls_2d();
  const std::string path = file("two_d.h5");
  write_md_checkpoint<2>(path, md->snapshot(), {});
  const std::string message = input_error_of([&] { read_md_checkpoint<3>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("2D run, expected 3D"), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, OtherVersionIsAnInputError) {
  const std::string path = file("future.h5");
  {
    H5File f = H5File::create(path);
    f.write_attribute("/", "format", "forcechain-md-checkpoint");
    f.write_attribute("/", "version", 3LL);
    f.write_attribute("/", "dim", 2LL);
    f.commit();
  }
  const std::string message = input_error_of([&] { read_md_checkpoint<2>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("version 3"), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, TruncatedFileIsAnInputError) {
  auto md = walls_2d();
  md->run(50);
  const std::string path = file("truncated.h5");
  write_md_checkpoint<2>(path, md->snapshot(), some_protocol());
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  const std::string message = input_error_of([&] { read_md_checkpoint<2>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST_F(MdCheckpointTest, CheckpointWithoutItsDataIsAnInputErrorNamingTheDataset) {
  const std::string path = file("hollow.h5");
  {
    H5File f = H5File::create(path);
    f.write_attribute("/", "format", "forcechain-md-checkpoint");
    f.write_attribute("/", "version", 1LL);
    f.write_attribute("/", "dim", 3LL);
    f.create_group("/protocol");
    f.write_attribute("/protocol", "protocol", "");
    f.write_attribute("/protocol", "phase", "");
    f.write_attribute("/protocol", "scene", "");
    f.write_attribute("/protocol", "value_keys", "");
    f.write("/protocol/values", std::vector<double>{}, 0, 1, "");
    f.commit();
  }
  const std::string message = input_error_of([&] { read_md_checkpoint<3>(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("time"), std::string::npos) << message;
}

/// A checkpoint of the 3D case with one dataset replaced by `tamper`; returns the InputError
/// message of reading it.
std::string read_tampered(const std::string& path, const std::function<void(H5File&)>& tamper) {
  const MdSnapshot<3> s = compressed_3d()->snapshot();
  {
    H5File f = H5File::create(path);
    f.write_attribute("/", "format", "forcechain-md-checkpoint");
    f.write_attribute("/", "version", 2LL);
    f.write_attribute("/", "dim", 3LL);
    write_md_snapshot<3>(f, s, "");
    f.create_group("/protocol");
    for (const char* name : {"protocol", "phase", "scene", "value_keys"})
      f.write_attribute("/protocol", name, "");
    f.write("/protocol/values", std::vector<double>{}, 0, 1, "");
    tamper(f);
    f.commit();
  }
  return input_error_of([&] { read_md_checkpoint<3>(path); });
}

TEST_F(MdCheckpointTest, DatasetOfTheWrongShapeIsAnInputError) {
  const std::string path = file("bad_shape.h5");
  const std::string message = read_tampered(path, [](H5File& f) {
    // Velocities of one particle fewer.
    const std::size_t n = f.read<double>("/particles/position").rows() - 1;
    f.write("/particles/velocity", std::vector<double>(3 * n, 0.0), n, 3, "m/s");
  });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("/particles/velocity has shape 59×3, expected 60×3"), std::string::npos)
      << message;
}

TEST_F(MdCheckpointTest, PairIndexOutsideTheParticlesIsAnInputError) {
  const std::string path = file("bad_index.h5");
  const std::string message = read_tampered(path, [](H5File& f) {
    auto j = f.read<int>("/contact_state/neighbours/j");
    ASSERT_GT(j.values.size(), 0u);
    j.values.back() = 60;
    f.write("/contact_state/neighbours/j", j.values, j.values.size(), 1, "1");
  });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("/contact_state/neighbours/j has 60"), std::string::npos) << message;
}

// Each method stores its own contact state: one of another method (a CD checkpoint's) is not
// read as MD's.
TEST_F(MdCheckpointTest, AnotherMethodsContactStateIsAnInputError) {
  const std::string path = file("cd_state.h5");
  const std::string message =
      read_tampered(path, [](H5File& f) { f.write_attribute("/contact_state", "method", "cd"); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("/contact_state holds the contact state of method \"cd\""),
            std::string::npos)
      << message;
}

// A checkpoint of version 1 (the cell's attributes and the contact state on the root, the
// walls in /walls), written by the build before the groups: tests/io/data holds
// handmade_snapshot_2d() with handmade_protocol() as that build wrote it. It reads back as
// that state, field by field, and with its protocol state.
TEST_F(MdCheckpointTest, Version1CheckpointStillReads) {
  const std::string path = std::string(FORCECHAIN_IO_TEST_DATA) + "/md_checkpoint_v1_2d.h5";
  const H5File h5 = H5File::open_read(path);
  ASSERT_EQ(h5.read_integer_attribute("/", "version"), std::vector<long long>{1});
  ASSERT_TRUE(h5.exists("/neighbours/i"));  // the version 1 layout
  const MdCheckpoint<2> back = read_md_checkpoint<2>(path);
  expect_same_snapshot(testing::handmade_snapshot_2d(), back.snapshot);
  const MdProtocolState protocol = testing::handmade_protocol();
  EXPECT_EQ(back.protocol.protocol, protocol.protocol);
  EXPECT_EQ(back.protocol.phase, protocol.phase);
  EXPECT_EQ(back.protocol.scene, protocol.scene);
  EXPECT_EQ(back.protocol.values, protocol.values);
  // The same state written now (version 2) reads back alike.
  write_md_checkpoint<2>(file("v2.h5"), back.snapshot, back.protocol);
  expect_same_snapshot(back.snapshot, read_md_checkpoint<2>(file("v2.h5")).snapshot);
}

TEST_F(MdCheckpointTest, UnwritableDirectoryIsAnInputErrorAndLeavesNoFile) {
  auto md = walls_2d();
  const std::string path = file("no/such/dir/c.h5");
  EXPECT_THROW(write_md_checkpoint<2>(path, md->snapshot(), {}), InputError);
  EXPECT_FALSE(exists(path));
}

TEST_F(MdCheckpointTest, InconsistentSnapshotOrBadKeyIsRefusedBeforeWriting) {
  auto md = walls_2d();
  MdSnapshot<2> s = md->snapshot();
  s.history.pop_back();
  const std::string path = file("c.h5");
  EXPECT_THROW(write_md_checkpoint<2>(path, s, {}), std::invalid_argument);
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));
  MdProtocolState protocol;
  protocol.values["two\nlines"] = 1;
  EXPECT_THROW(write_md_checkpoint<2>(path, md->snapshot(), protocol), std::invalid_argument);
  EXPECT_FALSE(exists(path));
}

// A failed rewrite keeps the previous checkpoint intact (written to a partial name first).
TEST_F(MdCheckpointTest, FailedRewriteKeepsThePreviousCheckpoint) {
  auto md = walls_2d();
  const std::string path = file("c.h5");
  write_md_checkpoint<2>(path, md->snapshot(), some_protocol());
  const MdSnapshot<2> before = md->snapshot();
  md->run(20);
  MdSnapshot<2> bad = md->snapshot();
  bad.particles.mass.pop_back();
  EXPECT_THROW(write_md_checkpoint<2>(path, bad, {}), std::invalid_argument);
  expect_same_snapshot(before, read_md_checkpoint<2>(path).snapshot);
}

}  // namespace
}  // namespace forcechain::io
