#include "dem/materials.h"

#include <cmath>

#include "dem/law_checks.h"

namespace forcechain::dem {

namespace {

using detail::check;

void check_common(const std::string& who, double friction, double restitution,
                  double rolling_friction, double poisson_ratio) {
  check(std::isfinite(friction) && friction >= 0, who, "friction", friction,
        "must be non-negative");
  check(std::isfinite(restitution) && restitution > 0 && restitution <= 1, who, "restitution",
        restitution, "must lie in (0, 1]");
  check(std::isfinite(rolling_friction) && rolling_friction >= 0, who, "rolling friction",
        rolling_friction, "must be non-negative");
  check(std::isfinite(poisson_ratio) && poisson_ratio > -1 && poisson_ratio <= 0.5, who,
        "Poisson ratio", poisson_ratio, "must lie in (-1, 0.5]");
}

double shear_modulus(double youngs, double poisson) { return youngs / (2 * (1 + poisson)); }

// Hertz's compliance (1 − ν²)/E and Mindlin's (2 − ν)/G; 0 for a rigid body.
double normal_compliance(double youngs, double poisson) {
  return std::isinf(youngs) ? 0 : (1 - poisson * poisson) / youngs;
}
double shear_compliance(double youngs, double poisson) {
  return std::isinf(youngs) ? 0 : (2 - poisson) / shear_modulus(youngs, poisson);
}

}  // namespace

void Material::validate() const {
  const std::string who = "material \"" + name + "\"";
  check(std::isfinite(density) && density > 0, who, "density", density, "must be positive");
  check(!std::isnan(youngs_modulus) && youngs_modulus > 0, who, "Young's modulus", youngs_modulus,
        "must be positive");
  check(!std::isnan(normal_stiffness) && normal_stiffness > 0, who, "normal stiffness",
        normal_stiffness, "must be positive");
  check(std::isfinite(tangential_stiffness_ratio) && tangential_stiffness_ratio > 0, who,
        "tangential stiffness ratio", tangential_stiffness_ratio, "must be positive");
  check_common(who, friction, restitution, rolling_friction, poisson_ratio);
}

void WallMaterial::validate() const {
  const std::string who = "wall \"" + name + "\"";
  check(!std::isnan(youngs_modulus) && youngs_modulus > 0, who, "Young's modulus", youngs_modulus,
        "must be positive (infinity: rigid)");
  check(!std::isnan(normal_stiffness) && normal_stiffness > 0, who, "normal stiffness",
        normal_stiffness, "must be positive (infinity: rigid)");
  check(std::isfinite(tangential_stiffness_ratio) && tangential_stiffness_ratio > 0, who,
        "tangential stiffness ratio", tangential_stiffness_ratio, "must be positive");
  check_common(who, friction, restitution, rolling_friction, poisson_ratio);
}

void PairParameters::validate(const std::string& pair_name) const {
  const std::string who = "pair " + pair_name;
  detail::check_positive(who, "normal stiffness", normal_stiffness);
  detail::check_positive(who, "tangential stiffness", tangential_stiffness);
  detail::check_positive(who, "effective Young's modulus", effective_youngs_modulus);
  detail::check_positive(who, "effective shear modulus", effective_shear_modulus);
  check_common(who, friction, restitution, rolling_friction, 0);
}

double harmonic_mean(double a, double b) {
  if (std::isinf(a)) return 2 * b;
  if (std::isinf(b)) return 2 * a;
  return 2 * a * b / (a + b);
}

namespace {

template <class A, class B>
PairParameters mix_any(const A& a, const B& b) {
  PairParameters p;
  p.normal_stiffness = harmonic_mean(a.normal_stiffness, b.normal_stiffness);
  p.tangential_stiffness = harmonic_mean(a.tangential_stiffness_ratio * a.normal_stiffness,
                                         b.tangential_stiffness_ratio * b.normal_stiffness);
  p.effective_youngs_modulus = 1 / (normal_compliance(a.youngs_modulus, a.poisson_ratio) +
                                    normal_compliance(b.youngs_modulus, b.poisson_ratio));
  p.effective_shear_modulus = 1 / (shear_compliance(a.youngs_modulus, a.poisson_ratio) +
                                   shear_compliance(b.youngs_modulus, b.poisson_ratio));
  p.friction = std::min(a.friction, b.friction);
  p.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
  p.restitution = std::sqrt(a.restitution * b.restitution);
  return p;
}

}  // namespace

PairParameters mix(const Material& a, const Material& b) {
  a.validate();
  b.validate();
  return mix_any(a, b);
}

PairParameters mix(const Material& particle, const WallMaterial& wall) {
  particle.validate();
  wall.validate();
  // Two rigid bodies have no finite stiffness: a wall needs a deformable partner.
  return mix_any(particle, wall);
}

int MaterialTable::add(const Material& material) {
  material.validate();
  materials_.push_back(material);
  rebuild();
  return materials() - 1;
}

int MaterialTable::add_wall(const WallMaterial& wall) {
  wall.validate();
  walls_.push_back(wall);
  rebuild();
  return walls() - 1;
}

void MaterialTable::rebuild() {
  const int m = materials(), w = walls();
  std::vector<PairParameters> pairs(m * m), wall_pairs(m * w);
  std::vector<char> pair_over(m * m, 0), wall_over(m * w, 0);
  const int old_m = built_materials_, old_w = built_walls_;
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const bool kept = a < old_m && b < old_m && pair_overridden_[a * old_m + b];
      pairs[a * m + b] = kept ? pairs_[a * old_m + b] : mix_any(materials_[a], materials_[b]);
      pair_over[a * m + b] = kept;
    }
    for (int k = 0; k < w; ++k) {
      const bool kept = a < old_m && k < old_w && wall_pair_overridden_[a * old_w + k];
      wall_pairs[a * w + k] = kept ? wall_pairs_[a * old_w + k] : mix_any(materials_[a], walls_[k]);
      wall_over[a * w + k] = kept;
    }
  }
  pairs_ = std::move(pairs);
  wall_pairs_ = std::move(wall_pairs);
  pair_overridden_ = std::move(pair_over);
  wall_pair_overridden_ = std::move(wall_over);
  built_materials_ = m;
  built_walls_ = w;
}

const Material& MaterialTable::material(int index) const {
  check(index >= 0 && index < materials(), "MaterialTable", "material index", index,
        "is not a material of the table");
  return materials_[index];
}

const WallMaterial& MaterialTable::wall(int index) const {
  check(index >= 0 && index < walls(), "MaterialTable", "wall index", index,
        "is not a wall of the table");
  return walls_[index];
}

void MaterialTable::set_pair(int a, int b, const PairParameters& parameters) {
  parameters.validate("\"" + material(a).name + "\"-\"" + material(b).name + "\"");
  const int m = materials();
  pairs_[a * m + b] = pairs_[b * m + a] = parameters;
  pair_overridden_[a * m + b] = pair_overridden_[b * m + a] = 1;
}

void MaterialTable::set_wall_pair(int a, int k, const PairParameters& parameters) {
  parameters.validate("\"" + material(a).name + "\"-\"" + wall(k).name + "\"");
  wall_pairs_[a * walls() + k] = parameters;
  wall_pair_overridden_[a * walls() + k] = 1;
}

const PairParameters& MaterialTable::pair(int a, int b) const {
  material(a);
  material(b);
  return pairs_[a * materials() + b];
}

const PairParameters& MaterialTable::wall_pair(int a, int k) const {
  material(a);
  wall(k);
  return wall_pairs_[a * walls() + k];
}

}  // namespace forcechain::dem
