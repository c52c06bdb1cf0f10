#pragma once
// The state of a soft-contact MD run (physics.md §3) as plain data: the particles, the walls
// and the cell, the neighbour list's memory, the contacts' histories and forces, and the
// snapshot of all of it that a checkpoint holds. The particles and the cell are those of any
// granular system (dem/granular_system.h: CD reuses them); the integrator that advances them
// (dem::MdSystem), the contact laws and their materials live in dem/; io/ writes and reads
// these types without them.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/vec.h"

namespace forcechain {

/// Particle state in structure-of-arrays form: one std::vector per quantity, indexed by
/// particle, so that the integrator's loops stream through contiguous arrays. Spheres in 3D,
/// disks in 2D (mass and moment of inertia per unit thickness, physics.md: plane problems of
/// unit thickness). dem/particle_state.h makes one from a packing and its materials.
template <int dim>
struct ParticleState {
  std::vector<Vec<dim>> position;                 // centre [m]
  std::vector<Vec<dim>> velocity;                 // [m/s]
  std::vector<Vec<dim>> force;                    // resultant force [N]
  std::vector<AngularVec<dim>> angular_velocity;  // [1/s] (z only in 2D)
  std::vector<AngularVec<dim>> torque;            // [N·m]
  std::vector<double> radius;                     // [m]
  std::vector<double> mass;                       // [kg]
  std::vector<double> inertia;                    // moment of inertia about the centre [kg·m²]
  std::vector<int> material;                      // index in the MaterialTable (dem/materials.h)
  /// Empty, or per particle the wall it is clamped to (−1: free). A clamped particle is a
  /// platen particle: it moves with its wall along the wall's normal and does not rotate
  /// (MdSystem); the part of the load this takes goes to the wall.
  std::vector<int> clamp;
  /// Empty, or per particle 1 when its rotation is held: its angular velocity keeps the value
  /// it has (0 unless set), whatever the torque on it (a block that slides without rolling, a
  /// spin imposed). The torque is still computed and reported.
  std::vector<int> rotation_held;

  std::size_t size() const { return position.size(); }
  /// Appends a particle at rest with no force; returns its index.
  int add(const Vec<dim>& center, double radius, double mass, double inertia, int material = 0);

  /// InputError naming the first bad particle: mismatched array sizes, non-finite values,
  /// non-positive radius, mass or inertia, material index outside [0, materials) (the size of
  /// the material table), a clamp array of another length or a clamp below −1 (the wall
  /// indices are MdSystem's to check), a rotation_held array of another length or with an
  /// entry other than 0 and 1.
  void validate(int materials) const;
};

/// A rigid planar wall of MD: a plane through `point` whose unit `normal` points out of the
/// wall into the sample; particles on that side touch it when their centre is closer than
/// their radius. A strain-controlled wall moves with a prescribed velocity (it does not
/// rotate); a stress-controlled wall is a servo on top of this, reading the recorded force
/// resultant and setting the velocity.
template <int dim>
struct PlaneWall {
  std::string name = "wall";
  Vec<dim> point = Vec<dim>::Zero();     // a point of the plane [m]
  Vec<dim> normal = Vec<dim>::UnitY();   // unit, from the wall into the sample
  Vec<dim> velocity = Vec<dim>::Zero();  // prescribed translation velocity [m/s]
  int material = 0;                      // WallMaterial index in the MaterialTable
  /// Resultant force of the particles on the wall at the last force evaluation [N]
  /// (per unit thickness in 2D with the linear law), and its number of contacts.
  Vec<dim> force = Vec<dim>::Zero();
  int contacts = 0;

  /// Signed distance of x from the plane, positive on the sample side [m].
  double distance(const Vec<dim>& x) const { return (x - point).dot(normal); }
  /// Normal force on the wall, compression positive: −force·normal [N].
  double normal_force() const { return -force.dot(normal); }
  /// InputError naming the wall: non-unit or non-finite normal, non-finite point or
  /// velocity, material outside [0, wall_materials) (the table's wall materials).
  void validate(int wall_materials) const;
};

/// One candidate pair of a neighbour list (dem/neighbour_search.h): i < j, and the periodic
/// image of j that is within reach of i.
template <int dim>
struct NeighbourPair {
  int i, j;
  std::array<int, dim> image;  // periodic image counts per axis (0 on non-periodic axes)
};

/// Everything a neighbour list remembers, for checkpoints: a list restored from it makes the
/// same rebuild decisions and the same pairs as the one it was taken from.
template <int dim>
struct NeighbourListState {
  std::vector<NeighbourPair<dim>> pairs;
  std::vector<std::size_t> row_begin;
  std::vector<Vec<dim>> reference_positions;
  Box<dim> reference_box;
  double reference_offset = 0;
  std::array<int, dim> reference_wrap{};
  bool built = false;
  std::size_t candidate_checks = 0, builds = 0;
  int levels = 0;
};

/// The history slot of one contact's tangential spring (dem/tangential_spring.h), owned by the
/// caller (kept per pair across steps, dropped when the contact opens).
template <int dim>
struct TangentialHistory {
  Vec<dim> spring = Vec<dim>::Zero();  // stored spring force on i [N]
  Vec<dim> normal = Vec<dim>::Zero();  // the normal the spring was stored with (0: none)
  bool sliding = false;                // the last update hit the Coulomb cap
};

/// The history of one contact's rolling resistance (dem/rolling_resistance.h).
template <int dim>
struct RollingHistory {
  AngularVec<dim> moment = AngularVec<dim>::Zero();  // stored rolling moment on i [N·m]
  bool rolling = false;                              // the last update hit the cap
};

/// Everything a contact keeps from step to step (kept per pair, dropped when it opens).
template <int dim>
struct ContactHistory {
  TangentialHistory<dim> tangential;
  RollingHistory<dim> rolling;
};

/// What a contact law returns for one pair: the force and rolling moment of j on i.
template <int dim>
struct ContactForce {
  double normal_force = 0;                                   // f_n, compressive > 0 [N]
  Vec<dim> tangential_force = Vec<dim>::Zero();              // f_t on i [N]
  AngularVec<dim> rolling_moment = AngularVec<dim>::Zero();  // M_r on i [N·m]
  /// −f_n n + f_t.
  Vec<dim> force_on_i(const Vec<dim>& normal) const {
    return -normal_force * normal + tangential_force;
  }
};

/// Per contact of the last force evaluation (particle pairs).
template <int dim>
struct MdContact {
  int i, j;
  Vec<dim> point, normal, branch;
  ContactForce<dim> force;
};

/// The cell and boundary of a sample (dem/cell_boundary.h), shared by the methods that advance
/// it (MD, CD): the box (a periodic cell's extents), the walls with their velocities (set by
/// the protocols' servos) and last resultants, the cell's velocity gradient and its
/// Lees–Edwards offset.
template <int dim>
struct CellState {
  Box<dim> box;
  std::vector<PlaneWall<dim>> walls;
  Mat<dim> velocity_gradient = Mat<dim>::Zero();  // [1/s]
  double lees_edwards_offset = 0;                 // [m]
};

/// MD's contact state: the neighbour list's memory, the contacts' histories (pairs and walls),
/// the last force evaluation's contacts and sums, and the pair interactions' states. A method
/// keeps its own contact state beside the particles and the cell (CD: its impulses).
template <int dim>
struct MdContactState {
  NeighbourListState<dim> neighbours;
  std::vector<ContactHistory<dim>> history;                    // parallel to neighbours.pairs
  std::vector<std::vector<ContactHistory<dim>>> wall_history;  // [wall][particle]
  std::vector<MdContact<dim>> contacts;
  double wall_contact_force_sum = 0;
  int wall_contact_count = 0;
  Mat<dim> stress_moment = Mat<dim>::Zero();
  std::vector<std::vector<double>> interaction_states;  // in the order they were added
};

/// The whole dynamic state of an MdSystem (dem/md_integrator.h), for checkpoints:
/// restore(snapshot()) continues the run bit for bit (serial). Its parts are those a
/// checkpoint stores as separate groups (io/md_checkpoint.h): the particles, the cell and
/// walls (CellState), MD's contact state (MdContactState), and the clock.
template <int dim>
struct MdSnapshot : CellState<dim>, MdContactState<dim> {
  ParticleState<dim> particles;
  double time = 0;
  long steps = 0;
  bool friction_enabled = true;
};

}  // namespace forcechain
