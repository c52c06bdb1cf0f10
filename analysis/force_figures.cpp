#include "analysis/force_figures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace forcechain::analysis {
namespace {

void require_sample(const std::vector<double>& values, const char* where) {
  require_input(!values.empty(),
                std::string(where) + ": empty sample; expected at least one value");
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))  // message built only on failure
      throw InputError(std::string(where) + ": value " + std::to_string(k) +
                       " is not finite; expected a finite number");
}

}  // namespace

double fraction_below_mean(const std::vector<double>& values) {
  require_sample(values, "fraction_below_mean");
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / double(values.size());
  const auto below =
      std::count_if(values.begin(), values.end(), [mean](double v) { return v < mean; });
  return double(below) / double(values.size());
}

double fraction_tensile(const std::vector<double>& values, SignConvention convention) {
  require_sample(values, "fraction_tensile");
  const bool negative_is_tensile = convention == SignConvention::compression_positive;
  const auto tensile = std::count_if(values.begin(), values.end(),
                                     [&](double v) { return negative_is_tensile ? v < 0 : v > 0; });
  return double(tensile) / double(values.size());
}

double pdf_peak_position(const Histogram& histogram, PeakEstimate estimate) {
  const std::size_t n = histogram.bins();
  require_input(n > 0 && histogram.density.size() == n && histogram.edges.size() == n + 1,
                "pdf_peak_position: malformed histogram (" + std::to_string(n) + " bins, " +
                    std::to_string(histogram.edges.size()) + " edges)");
  const std::size_t k =
      std::size_t(std::max_element(histogram.density.begin(), histogram.density.end()) -
                  histogram.density.begin());
  require_input(histogram.counts[k] > 0, "pdf_peak_position: the histogram has no counts");
  const double centre = histogram.centre(k);
  if (estimate == PeakEstimate::densest_bin || k == 0 || k + 1 == n) return centre;

  const bool log = histogram.logarithmic;
  auto coordinate = [&](std::size_t i) {
    return log ? std::log(histogram.centre(i)) : histogram.centre(i);
  };
  const double x0 = coordinate(k - 1), x1 = coordinate(k), x2 = coordinate(k + 1);
  const double y0 = histogram.density[k - 1], y1 = histogram.density[k],
               y2 = histogram.density[k + 1];
  // Vertex of the parabola through three points (unequal spacing allowed).
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
  const double curvature = (d12 - d01) / (x2 - x0);  // half the second derivative
  if (!(curvature < 0)) return centre;
  double vertex = 0.5 * (x0 + x1) - d01 / (2 * curvature);
  const double lo = log ? std::log(histogram.edges[k]) : histogram.edges[k];
  const double hi = log ? std::log(histogram.edges[k + 1]) : histogram.edges[k + 1];
  vertex = std::clamp(vertex, lo, hi);
  return log ? std::exp(vertex) : vertex;
}

}  // namespace forcechain::analysis
