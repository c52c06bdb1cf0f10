#pragma once
// Materials and per-pair contact parameters (physics.md §3: parameters per pair of
// materials, walls with their own μ). Every pair's parameters come from explicit mixing
// rules, stated here once; a table can override any pair.
//
// Mixing rules (i, j the two materials; a wall is a material with infinite stiffness):
//  - E* = [(1 − ν_i²)/E_i + (1 − ν_j²)/E_j]⁻¹ and G* = [(2 − ν_i)/G_i + (2 − ν_j)/G_j]⁻¹,
//    G = E/(2(1 + ν)): Hertz's and Mindlin's effective moduli, exact for elastic bodies
//    (a rigid wall drops its term).
//  - spring stiffnesses of the linear law (k_n, k_t): harmonic mean 2 k_i k_j/(k_i + k_j),
//    i.e. twice the springs in series, so that a pair of one material keeps that material's
//    k and a rigid wall (k = ∞) gives 2 k_i, as E* doubles against a rigid wall.
//  - friction μ and rolling friction μ_r: the minimum. A contact slides on its slipperier
//    surface; a frictionless material (μ = 0, as in the compaction protocol) or a smooth wall
//    makes all its contacts frictionless, and the pair never exceeds either material's μ.
//  - restitution: the geometric mean √(e_i e_j) (stays in (0, 1], e for one material).
#include <limits>
#include <string>
#include <vector>

namespace forcechain::dem {

struct Material {
  std::string name = "material";
  double density = 2500;          // ρ [kg/m³]
  double youngs_modulus = 70e9;   // E [Pa] (Hertz–Mindlin)
  double poisson_ratio = 0.25;    // ν in (−1, 0.5]
  double friction = 0.4;          // μ ≥ 0 (physics.md §3 default)
  double restitution = 0.9;       // e in (0, 1]
  double rolling_friction = 0;    // μ_r ≥ 0 (0: no rolling resistance)
  double normal_stiffness = 1e6;  // k_n [N/m] of the linear law
  /// k_t/k_n of the linear law; 2/7 after Silbert et al. (PRE 2001), which makes the
  /// tangential and normal oscillation frequencies of spheres equal.
  double tangential_stiffness_ratio = 2.0 / 7.0;

  /// InputError naming the material, the entry and its value.
  void validate() const;
};

/// A rigid planar wall: only its surface properties (and optionally finite stiffnesses)
/// enter the pair.
struct WallMaterial {
  std::string name = "wall";
  double friction = 0.4;
  double restitution = 0.9;
  double rolling_friction = 0;
  double youngs_modulus = std::numeric_limits<double>::infinity();  // rigid by default
  double poisson_ratio = 0;
  double normal_stiffness = std::numeric_limits<double>::infinity();
  double tangential_stiffness_ratio = 2.0 / 7.0;

  void validate() const;
};

/// Parameters of one contact pair, what the laws are constructed from.
struct PairParameters {
  double normal_stiffness = 0;          // k_n [N/m]        (LinearNormal)
  double tangential_stiffness = 0;      // k_t [N/m]        (TangentialSpring::linear)
  double effective_youngs_modulus = 0;  // E* [Pa]          (HertzMindlin)
  double effective_shear_modulus = 0;   // G* [Pa]          (TangentialSpring::mindlin)
  double friction = 0;                  // μ
  double rolling_friction = 0;          // μ_r
  double restitution = 1;               // e

  /// InputError naming the pair (`pair "glass"–"steel"`), the entry and its value.
  void validate(const std::string& pair_name) const;
};

/// 2 a b/(a + b); 2 a when b = ∞ (and 2 b when a = ∞).
double harmonic_mean(double a, double b);

PairParameters mix(const Material& a, const Material& b);
PairParameters mix(const Material& particle, const WallMaterial& wall);

/// Materials and walls by index, with the mixed parameters of every pair and explicit
/// per-pair overrides.
class MaterialTable {
 public:
  int add(const Material& material);  // validated; returns its index
  int add_wall(const WallMaterial& wall);
  /// Replaces the mixed parameters of a pair (symmetric); validated.
  void set_pair(int material_a, int material_b, const PairParameters& parameters);
  void set_wall_pair(int material, int wall, const PairParameters& parameters);

  const Material& material(int index) const;
  const WallMaterial& wall(int index) const;
  int materials() const { return static_cast<int>(materials_.size()); }
  int walls() const { return static_cast<int>(walls_.size()); }

  const PairParameters& pair(int material_a, int material_b) const;
  const PairParameters& wall_pair(int material, int wall) const;

 private:
  void rebuild();
  std::vector<Material> materials_;
  std::vector<WallMaterial> walls_;
  std::vector<PairParameters> pairs_;       // materials × materials, row-major
  std::vector<PairParameters> wall_pairs_;  // materials × walls
  std::vector<char> pair_overridden_, wall_pair_overridden_;
  int built_materials_ = 0, built_walls_ = 0;  // the sizes the pair tables were built for
};

}  // namespace forcechain::dem
