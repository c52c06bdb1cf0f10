#pragma once
// Comparison of two force networks on the same packing (physics.md §7), e.g. `lem` against
// `md`: contacts matched by particle pair, correlation of their forces.
#include <array>
#include <cstddef>
#include <vector>

#include "core/contact_network.h"

namespace forcechain::analysis {

/// Pearson product-moment correlation r = cov(x, y)/(σ_x σ_y) (GSL's gsl_stats_correlation).
/// NaN when the lengths differ, n < 2, or either sample has zero variance (r undefined).
double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y);

struct ContactMatch {
  std::size_t first;   // contact index in the first network
  std::size_t second;  // contact index in the second network
  bool reversed;       // the pair is (i, j) in one and (j, i) in the other
};

struct NetworkComparison {
  std::size_t first_contacts = 0, second_contacts = 0;
  std::size_t matched = 0;
  std::size_t unmatched_first = 0;    // contacts of the first network with no partner
  std::size_t unmatched_second = 0;   // contacts of the second network with no partner
  std::size_t reversed = 0;           // matches whose pair order differs
  std::vector<ContactMatch> matches;  // in the order of the first network
  /// Pearson r over the matched pairs of the normal forces f_n (symmetric in the pair order,
  /// so comparable as is) and of the tangential force magnitudes |f_t| (the vector flips when
  /// the order is reversed; the magnitude does not). NaN if undefined (see pearson_correlation).
  double normal_force_correlation = 0;
  double tangential_force_correlation = 0;
};

/// Contacts are matched by unordered particle pair {i, j}. A pair listed k times in one network
/// and m times in the other (several contact points) gives min(k, m) matches, in the order
/// they are listed; the rest are unmatched. The two networks must index the same particles
/// (same packing); kinds are not compared.
template <int dim>
NetworkComparison compare_networks(const ContactNetwork<dim>& first,
                                   const ContactNetwork<dim>& second);

}  // namespace forcechain::analysis
