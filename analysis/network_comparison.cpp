#include "analysis/network_comparison.h"

#include <gsl/gsl_statistics_double.h>

#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <utility>

namespace forcechain::analysis {

double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = x.size();
  if (y.size() != n || n < 2) return nan;
  // Zero variance makes r 0/0; GSL would return NaN or ±inf depending on round-off.
  if (gsl_stats_variance(x.data(), 1, n) <= 0 || gsl_stats_variance(y.data(), 1, n) <= 0)
    return nan;
  return gsl_stats_correlation(x.data(), 1, y.data(), 1, n);
}

template <int dim>
NetworkComparison compare_networks(const ContactNetwork<dim>& first,
                                   const ContactNetwork<dim>& second) {
  NetworkComparison out;
  out.first_contacts = first.size();
  out.second_contacts = second.size();
  auto key = [](const std::array<int, 2>& p) {
    return std::make_pair(std::min(p[0], p[1]), std::max(p[0], p[1]));
  };
  std::map<std::pair<int, int>, std::deque<std::size_t>> in_second;
  for (std::size_t c = 0; c < second.size(); ++c) in_second[key(second.pairs[c])].push_back(c);

  std::vector<double> fn1, fn2, ft1, ft2;
  for (std::size_t c = 0; c < first.size(); ++c) {
    auto it = in_second.find(key(first.pairs[c]));
    if (it == in_second.end() || it->second.empty()) {
      ++out.unmatched_first;
      continue;
    }
    const std::size_t s = it->second.front();
    it->second.pop_front();
    const bool reversed = first.pairs[c][0] != second.pairs[s][0];
    out.matches.push_back({c, s, reversed});
    out.reversed += reversed;
    fn1.push_back(first.normal_force[c]);
    fn2.push_back(second.normal_force[s]);
    ft1.push_back(first.tangential_force[c].norm());
    ft2.push_back(second.tangential_force[s].norm());
  }
  out.matched = out.matches.size();
  out.unmatched_second = out.second_contacts - out.matched;
  out.normal_force_correlation = pearson_correlation(fn1, fn2);
  out.tangential_force_correlation = pearson_correlation(ft1, ft2);
  return out;
}

template NetworkComparison compare_networks<2>(const ContactNetwork<2>&, const ContactNetwork<2>&);
template NetworkComparison compare_networks<3>(const ContactNetwork<3>&, const ContactNetwork<3>&);

}  // namespace forcechain::analysis
