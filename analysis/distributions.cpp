#include "analysis/distributions.h"

#include <algorithm>
#include <sstream>

namespace forcechain::analysis {
namespace {

std::string str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

void require_sample(const std::vector<double>& values, const char* where) {
  require_input(!values.empty(),
                std::string(where) + ": empty sample; expected at least one value");
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))  // message built only on failure
      throw InputError(std::string(where) + ": value " + std::to_string(k) + " is " +
                       str(values[k]) + "; expected a finite number");
}

}  // namespace

// Hand-written rather than gsl_histogram: GSL's bins are all right-open, so a sample's largest
// value (the automatic upper edge) would fall outside; here the last bin is closed.
Histogram pdf(const std::vector<double>& values, const BinSpec& spec) {
  require_sample(values, "pdf");
  require_input(spec.bins > 0, "pdf: bins = 0; expected at least one bin");

  double lo = spec.min.value_or(0), hi = spec.max.value_or(0);
  if (!spec.min || !spec.max) {
    double vmin = INFINITY, vmax = -INFINITY;
    for (double v : values) {
      if (spec.logarithmic && v <= 0) continue;
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    require_input(std::isfinite(vmin),
                  "pdf: logarithmic bins but no positive value in the sample; expected values > 0");
    if (!spec.min) lo = vmin;
    if (!spec.max) hi = vmax;
  }
  require_input(
      std::isfinite(lo) && std::isfinite(hi) && lo < hi,
      "pdf: bin range [" + str(lo) + ", " + str(hi) +
          "] is empty; expected min < max (a single-valued sample has no automatic range: "
          "give min and max)");
  require_input(!spec.logarithmic || lo > 0,
                "pdf: logarithmic bins with min = " + str(lo) + "; expected min > 0");

  Histogram h;
  h.logarithmic = spec.logarithmic;
  h.samples = values.size();
  const std::size_t n = spec.bins;
  h.edges.resize(n + 1);
  if (spec.logarithmic) {
    const double l0 = std::log(lo), l1 = std::log(hi);
    for (std::size_t k = 0; k <= n; ++k)
      h.edges[k] = std::exp(l0 + (l1 - l0) * double(k) / double(n));
  } else {
    for (std::size_t k = 0; k <= n; ++k) h.edges[k] = lo + (hi - lo) * double(k) / double(n);
  }
  h.edges.front() = lo;  // exact ends, whatever exp/log rounding did
  h.edges.back() = hi;

  h.counts.assign(n, 0);
  for (double v : values) {
    if (v < lo || v > hi) {
      ++h.outside;
      continue;
    }
    // First edge > v, minus one: [e_k, e_{k+1}) against the stored edges; v = hi → last bin.
    std::size_t k =
        std::size_t(std::upper_bound(h.edges.begin(), h.edges.end(), v) - h.edges.begin());
    k = std::min(k == 0 ? 0 : k - 1, n - 1);
    ++h.counts[k];
  }
  h.density.resize(n);
  h.integral = 0;
  for (std::size_t k = 0; k < n; ++k) {
    h.density[k] = double(h.counts[k]) / (double(h.samples) * h.width(k));
    h.integral += h.density[k] * h.width(k);
  }
  return h;
}

Cdf cdf(const std::vector<double>& values) {
  require_sample(values, "cdf");
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  Cdf c;
  const double n = double(sorted.size());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    if (k + 1 < sorted.size() && sorted[k + 1] == sorted[k]) continue;  // merge ties
    c.values.push_back(sorted[k]);
    c.probability.push_back(double(k + 1) / n);
  }
  return c;
}

Normalised normalise_by(const std::vector<double>& values, double reference) {
  require_input(
      std::isfinite(reference) && reference != 0,
      "normalise_by: reference = " + str(reference) + "; expected a finite non-zero value");
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))  // message built only on failure
      throw InputError("normalise_by: value " + std::to_string(k) + " is " + str(values[k]) +
                       "; expected a finite number");
  Normalised out;
  out.reference = reference;
  out.values.reserve(values.size());
  for (double v : values) out.values.push_back(v / reference);
  return out;
}

Normalised normalise_by_mean(const std::vector<double>& values) {
  require_sample(values, "normalise_by_mean");
  double sum = 0, sum_abs = 0;
  for (double v : values) {
    sum += v;
    sum_abs += std::abs(v);
  }
  const double mean = sum / double(values.size());
  const double mean_abs = sum_abs / double(values.size());
  require_input(
      std::abs(mean) > 1e-12 * mean_abs && mean != 0,
      "normalise_by_mean: mean = " + str(mean) + " against mean |value| = " + str(mean_abs) +
          "; expected a mean that does not cancel (split compressive and tensile values first)");
  return normalise_by(values, mean);
}

SignSplit split_by_sign(const std::vector<double>& values) {
  SignSplit s;
  for (double v : values) {
    if (v > 0)
      s.compressive.push_back(v);
    else if (v < 0)
      s.tensile.push_back(-v);
    else
      ++s.zero;
  }
  return s;
}

template <int dim>
std::vector<double> tensor_component(const std::vector<Mat<dim>>& tensors, int i, int j) {
  require_input(i >= 0 && i < dim && j >= 0 && j < dim,
                "tensor_component: component (" + std::to_string(i) + ", " + std::to_string(j) +
                    ") in dim " + std::to_string(dim) + "; expected indices in [0, dim)");
  std::vector<double> out;
  out.reserve(tensors.size());
  for (const auto& t : tensors) out.push_back(t(i, j));
  return out;
}

template <int dim>
std::vector<double> tangential_force_magnitudes(const ContactNetwork<dim>& network) {
  std::vector<double> out;
  out.reserve(network.tangential_force.size());
  for (const auto& ft : network.tangential_force) out.push_back(ft.norm());
  return out;
}

template std::vector<double> tensor_component<2>(const std::vector<Mat<2>>&, int, int);
template std::vector<double> tensor_component<3>(const std::vector<Mat<3>>&, int, int);
template std::vector<double> tangential_force_magnitudes<2>(const ContactNetwork<2>&);
template std::vector<double> tangential_force_magnitudes<3>(const ContactNetwork<3>&);

}  // namespace forcechain::analysis
