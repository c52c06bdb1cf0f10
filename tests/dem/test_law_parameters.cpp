// Coefficient validation (InputError naming the entry and its value) and the mixing rules of
// materials.h.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "core/errors.h"
#include "dem/capillary.h"
#include "dem/cohesive_bond.h"
#include "dem/materials.h"
#include "dem/normal_laws.h"
#include "dem/rolling_resistance.h"
#include "dem/tangential_spring.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

// Expects InputError whose message holds every one of `words`.
void expect_input_error(const std::function<void()>& f, std::initializer_list<std::string> words) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& w : words)
      EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}

}  // namespace

TEST(LawParameters, NormalLawsNameTheBadCoefficient) {
  expect_input_error([] { LinearNormal(-1e4, 0); }, {"LinearNormal", "\"stiffness\"", "-10000"});
  expect_input_error([] { LinearNormal(1e4, -2); }, {"\"damping\"", "-2"});
  expect_input_error([] { LinearNormal::from_restitution(1e4, 0.0, 1); },
                     {"\"restitution\"", "= 0", "(0, 1]"});
  expect_input_error([] { LinearNormal::from_restitution(1e4, 1.2, 1); },
                     {"\"restitution\"", "1.2"});
  expect_input_error([] { LinearNormal::from_restitution(1e4, 0.5, -1); },
                     {"\"effective mass\"", "-1"});
  expect_input_error([] { HertzMindlin(-5e9); },
                     {"HertzMindlin", "Young's modulus", "-5000000000"});
  expect_input_error([] { HertzMindlin(5e9, 1.5); }, {"\"restitution\"", "1.5"});
  EXPECT_NO_THROW(LinearNormal::from_restitution(1e4, 1.0, 1));  // e = 1 allowed
}

TEST(LawParameters, FrictionAndSpringsNameTheBadCoefficient) {
  expect_input_error([] { TangentialSpring::linear(1e4, -0.1); },
                     {"TangentialSpring", "\"friction\"", "-0.1"});
  expect_input_error([] { TangentialSpring::linear(-1, 0.4); }, {"\"stiffness\"", "-1"});
  expect_input_error([] { TangentialSpring::mindlin(0, 0.4); }, {"shear modulus", "= 0"});
  expect_input_error([] { TangentialSpring::linear(1, 0.4, -3); }, {"\"damping\"", "-3"});
  expect_input_error([] { RollingResistance(1, -0.01); }, {"rolling friction", "-0.01"});
  expect_input_error([] { RollingResistance(0, 0.1); }, {"RollingResistance", "\"stiffness\""});
  expect_input_error([] { CohesiveBond({-1, 0, 0, 0}); }, {"CohesiveBond", "normal stiffness"});
  expect_input_error([] { CohesiveBond({1, -2, 0, 0}); }, {"tangential stiffness", "-2"});
  expect_input_error([] { CohesiveBond({1, 0, 0, 0}, {-1, 1, 1}); }, {"tensile strength", "-1"});
  expect_input_error([] { CapillaryLaw(-0.07); }, {"CapillaryLaw", "surface tension", "-0.07"});
  expect_input_error([] { CapillaryLaw(0.07, 2.0); }, {"contact angle", "= 2"});
  expect_input_error([] { CapillaryLaw(0.07, 0, 0); }, {"shape coefficient"});
  std::vector<LiquidBridge> pairs = {{1e-3, -1e-3, 0.0}};
  expect_input_error(
      [&] { distribute_liquid(pairs, 1e-9, CapillaryLaw(0.07), BridgeFormation::at_contact); },
      {"radius_j of pair 0", "-0.001"});
  expect_input_error(
      [&] { distribute_liquid(pairs, -1, CapillaryLaw(0.07), BridgeFormation::at_contact); },
      {"total liquid volume", "-1"});
}

TEST(LawParameters, MaterialsNameTheBadEntry) {
  Material glass;
  glass.name = "glass";
  glass.friction = -0.2;
  expect_input_error([&] { glass.validate(); }, {"material \"glass\"", "\"friction\"", "-0.2"});
  glass.friction = 0.3;
  glass.restitution = 1.1;
  expect_input_error([&] { glass.validate(); }, {"\"restitution\"", "1.1"});
  glass.restitution = 0.8;
  glass.normal_stiffness = -1;
  expect_input_error([&] { glass.validate(); }, {"\"normal stiffness\"", "-1"});
  glass.normal_stiffness = 1e6;
  glass.poisson_ratio = 0.7;
  expect_input_error([&] { glass.validate(); }, {"\"Poisson ratio\"", "0.7"});
  glass.poisson_ratio = 0.2;
  MaterialTable table;
  expect_input_error(
      [&] {
        Material m = glass;
        m.density = 0;
        table.add(m);
      },
      {"\"density\""});
  WallMaterial wall;
  wall.friction = -1;
  expect_input_error([&] { table.add_wall(wall); }, {"wall \"wall\"", "\"friction\""});
  const int g = table.add(glass);
  PairParameters bad = table.pair(g, g);
  bad.friction = -0.5;
  expect_input_error([&] { table.set_pair(g, g, bad); }, {"pair \"glass\"-\"glass\"", "-0.5"});
  expect_input_error([&] { table.pair(g, 3); }, {"material index", "3"});
}

TEST(Materials, MixingRules) {
  Material a, b;
  a.name = "a";
  a.youngs_modulus = 70e9;
  a.poisson_ratio = 0.2;
  a.friction = 0.5;
  a.restitution = 0.9;
  a.normal_stiffness = 1e6;
  b.name = "b";
  b.youngs_modulus = 200e9;
  b.poisson_ratio = 0.3;
  b.friction = 0.3;
  b.restitution = 0.4;
  b.normal_stiffness = 4e6;
  b.rolling_friction = 0.05;

  const PairParameters aa = mix(a, a);  // one material keeps its own values
  EXPECT_DOUBLE_EQ(aa.normal_stiffness, 1e6);
  EXPECT_DOUBLE_EQ(aa.tangential_stiffness, 2.0 / 7.0 * 1e6);
  EXPECT_DOUBLE_EQ(aa.friction, 0.5);
  EXPECT_DOUBLE_EQ(aa.restitution, 0.9);
  EXPECT_DOUBLE_EQ(aa.effective_youngs_modulus, 70e9 / (2 * (1 - 0.04)));

  const PairParameters ab = mix(a, b);
  EXPECT_DOUBLE_EQ(ab.normal_stiffness, 2 * 1e6 * 4e6 / 5e6);  // harmonic mean
  EXPECT_DOUBLE_EQ(ab.friction, 0.3);                          // minimum
  EXPECT_DOUBLE_EQ(ab.rolling_friction, 0);
  EXPECT_DOUBLE_EQ(ab.restitution, std::sqrt(0.9 * 0.4));  // geometric mean
  EXPECT_DOUBLE_EQ(ab.effective_youngs_modulus, 1 / ((1 - 0.04) / 70e9 + (1 - 0.09) / 200e9));
  const double ga = 70e9 / 2.4, gb = 200e9 / 2.6;
  EXPECT_DOUBLE_EQ(ab.effective_shear_modulus, 1 / ((2 - 0.2) / ga + (2 - 0.3) / gb));
  const PairParameters ba = mix(b, a);
  EXPECT_EQ(ab.normal_stiffness, ba.normal_stiffness);  // symmetric
  EXPECT_EQ(ab.effective_youngs_modulus, ba.effective_youngs_modulus);

  WallMaterial steel;  // rigid, its own friction
  steel.friction = 0.2;
  const PairParameters aw = mix(a, steel);
  EXPECT_DOUBLE_EQ(aw.effective_youngs_modulus, 70e9 / (1 - 0.04));  // twice the a–a value
  EXPECT_DOUBLE_EQ(aw.normal_stiffness, 2e6);
  EXPECT_DOUBLE_EQ(aw.friction, 0.2);
  EXPECT_DOUBLE_EQ(harmonic_mean(std::numeric_limits<double>::infinity(), 3), 6);

  MaterialTable table;
  const int ia = table.add(a), ib = table.add(b), iw = table.add_wall(steel);
  EXPECT_DOUBLE_EQ(table.pair(ia, ib).friction, 0.3);
  EXPECT_DOUBLE_EQ(table.wall_pair(ib, iw).friction, 0.2);
  PairParameters custom = table.pair(ia, ib);
  custom.friction = 0.45;  // an explicit pair value wins over the rule
  table.set_pair(ia, ib, custom);
  EXPECT_DOUBLE_EQ(table.pair(ib, ia).friction, 0.45);
  Material c = a;
  c.name = "c";
  table.add(c);  // adding a material keeps the override
  EXPECT_DOUBLE_EQ(table.pair(ia, ib).friction, 0.45);
  EXPECT_DOUBLE_EQ(table.pair(2, ib).friction, 0.3);
}
