// Size distributions (physics.md §1): sampled moments against the closed forms.
#include "core/size_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/errors.h"

namespace forcechain {
namespace {

struct Moments {
  double mean = 0, standard_error = 0;
};

Moments sample_moment(const SizeDistribution& sizes, int dim, int power, int n,
                      RandomStream& random) {
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double v = std::pow(sizes.sample_diameter(dim, random), power);
    sum += v;
    sum2 += v * v;
  }
  Moments m;
  m.mean = sum / n;
  m.standard_error = std::sqrt(std::max(0.0, sum2 / n - m.mean * m.mean) / (n - 1));
  return m;
}

TEST(SizeDistribution, SampledMomentsMatchClosedFormsWithinFourStandardErrors) {
  // The closed forms (mean_diameter_power) are independent of the sampler (inverse CDF);
  // 4 standard errors: a correct sampler fails with probability ~6e-5 per check.
  const int n = 200000;
  for (auto kind : {SizeDistributionKind::monodisperse, SizeDistributionKind::uniform_by_volume,
                    SizeDistributionKind::uniform_by_number}) {
    for (int dim : {2, 3}) {
      const SizeDistribution sizes{kind, 0.4, 2.0};
      RandomStream random(17 + dim, "sizes " + to_string(kind));
      for (int power : {1, dim}) {
        const Moments m = sample_moment(sizes, dim, power, n, random);
        const double expected = sizes.mean_diameter_power(dim, power);
        if (kind == SizeDistributionKind::monodisperse)
          EXPECT_DOUBLE_EQ(m.mean, expected);
        else
          EXPECT_NEAR(m.mean, expected, 4 * m.standard_error)
              << to_string(kind) << " dim " << dim << " power " << power;
      }
    }
  }
}

TEST(SizeDistribution, MeanDiameterMatchesHandIntegrals) {
  // Uniform by volume, dim 2: P(d) ∝ d^-2 on [1, 3]: ⟨d⟩ = ln 3 / (1 − 1/3), ⟨d²⟩ = 2/(2/3) = 3.
  const SizeDistribution v2{SizeDistributionKind::uniform_by_volume, 1, 3};
  EXPECT_NEAR(v2.mean_diameter(2), std::log(3.0) / (2.0 / 3.0), 1e-14);
  EXPECT_NEAR(v2.mean_diameter_power(2, 2), 3.0, 1e-14);
  // dim 3: P ∝ d^-3: norm (1 − 1/9)/2 = 4/9; ⟨d⟩ = (2/3)/(4/9) = 1.5; ⟨d³⟩ = 2/(4/9) = 4.5.
  EXPECT_NEAR(v2.mean_diameter(3), 1.5, 1e-14);
  EXPECT_NEAR(v2.mean_diameter_power(3, 3), 4.5, 1e-14);
  const SizeDistribution u{SizeDistributionKind::uniform_by_number, 1, 3};
  EXPECT_NEAR(u.mean_diameter(2), 2.0, 1e-14);
  EXPECT_NEAR(u.mean_diameter_power(2, 2), 13.0 / 3.0, 1e-14);
}

TEST(SizeDistribution, UniformByVolumeGivesEqualVolumeInEqualWidthClasses) {
  // Each of 10 equal-width classes of [d_min, d_max] must hold 1/10 of the particle volume
  // (physics.md §1). Expected volume per class: n·⟨d^dim⟩/10 exactly; tolerance 4 standard
  // errors of the class sum (its sample variance), per class.
  const int n = 400000, classes = 10;
  for (int dim : {2, 3}) {
    const double d_min = 0.5, d_max = 4.0;
    const SizeDistribution sizes{SizeDistributionKind::uniform_by_volume, d_min, d_max};
    // ⟨d^dim⟩ by hand: ∫ d^dim d^-dim / ∫ d^-dim = (d_max − d_min)/[(d_min^(1−dim) −
    // d_max^(1−dim))/(dim − 1)].
    const double norm = (std::pow(d_min, 1 - dim) - std::pow(d_max, 1 - dim)) / (dim - 1);
    const double expected = n * (d_max - d_min) / norm / classes;
    std::vector<double> sum(classes, 0), sum2(classes, 0);
    RandomStream random(5, "classes");
    for (int k = 0; k < n; ++k) {
      const double d = sizes.sample_diameter(dim, random);
      ASSERT_GE(d, d_min);
      ASSERT_LE(d, d_max);
      const int c = std::min(classes - 1, int((d - d_min) / (d_max - d_min) * classes));
      const double v = std::pow(d, dim);
      sum[c] += v;
      sum2[c] += v * v;
    }
    for (int c = 0; c < classes; ++c) {
      // Var of Σ_k v_k 1[k in c] over n draws: n (E[v² 1_c] − E[v 1_c]²).
      const double mean = sum[c] / n, variance = sum2[c] / n - mean * mean;
      EXPECT_NEAR(sum[c], expected, 4 * std::sqrt(n * variance)) << "dim " << dim << " class " << c;
    }
  }
}

TEST(SizeDistribution, SizeSpanAndFromSpanRoundTrip) {
  const SizeDistribution a{SizeDistributionKind::uniform_by_volume, 1, 3};
  EXPECT_DOUBLE_EQ(a.size_span(), 0.5);
  const auto b = SizeDistribution::from_span(a.kind, 0.5 * (a.d_min + a.d_max), a.size_span());
  EXPECT_NEAR(b.d_min, 1, 1e-14);
  EXPECT_NEAR(b.d_max, 3, 1e-14);
  EXPECT_EQ(b.kind, a.kind);
  for (double s : {0.0, 0.1, 0.5, 0.9}) {
    const auto c = SizeDistribution::from_span(SizeDistributionKind::uniform_by_number, 2.5, s);
    EXPECT_NEAR(c.size_span(), s, 1e-14);
    EXPECT_NEAR(0.5 * (c.d_min + c.d_max), 2.5, 1e-14);
  }
  EXPECT_THROW(SizeDistribution::from_span(SizeDistributionKind::uniform_by_number, 1, 1.0),
               InputError);
  EXPECT_THROW(SizeDistribution::from_span(SizeDistributionKind::uniform_by_number, 1, -0.1),
               InputError);
}

TEST(SizeDistribution, KindNamesRoundTrip) {
  for (auto kind : {SizeDistributionKind::monodisperse, SizeDistributionKind::uniform_by_volume,
                    SizeDistributionKind::uniform_by_number})
    EXPECT_EQ(parse_size_distribution_kind(to_string(kind)), kind);
  EXPECT_THROW(parse_size_distribution_kind("gaussian"), InputError);
}

}  // namespace
}  // namespace forcechain
