#pragma once
// PDFs and CDFs of forces, stresses and pressures, and the normalisations they need
// (physics.md §7). Pure functions over plain vectors: no I/O, no heavy library.
//
// Errors: an empty sample, a non-finite value, a range of zero width (for instance a
// single-valued sample with an automatic range) or a reference that cannot normalise
// throw forcechain::InputError with a message naming the function, the value found and
// what was expected. Nothing here returns NaN for bad input.
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/contact_network.h"
#include "core/errors.h"
#include "core/vec.h"

namespace forcechain::analysis {

/// How to bin a sample. Without min/max the range is [smallest, largest] value (for
/// logarithmic bins: of the positive values only; values ≤ 0 then count as outside).
struct BinSpec {
  std::size_t bins = 50;
  bool logarithmic = false;  // edges equally spaced in ln f (needs min > 0)
  std::optional<double> min;
  std::optional<double> max;
};

/// A binned probability density.
///
/// Bin k covers [edges[k], edges[k+1]) — right-open — except the last bin, which is closed
/// [edges[n−1], edges[n]], so that a sample's largest value (the automatic upper edge) is
/// counted. The bin of a value is decided against the stored edges exactly (no rounding
/// from (x − min)/width), so a value equal to an edge goes to the bin that starts there.
///
/// density[k] = counts[k] / (samples · width_k), where `samples` counts every value passed,
/// including those outside the range: Σ density·width = integral = (samples − outside) /
/// samples, which is 1 when the range holds the whole sample.
struct Histogram {
  std::vector<double> edges;    // bins + 1, increasing
  std::vector<double> density;  // per unit of the value
  std::vector<std::size_t> counts;
  double integral = 0;      // Σ density_k · width_k
  std::size_t samples = 0;  // all values passed
  std::size_t outside = 0;  // values outside [edges.front(), edges.back()]
  bool logarithmic = false;

  std::size_t bins() const { return counts.size(); }
  double width(std::size_t k) const { return edges[k + 1] - edges[k]; }
  /// Arithmetic centre of bin k for linear bins, geometric centre √(e_k e_{k+1}) for
  /// logarithmic bins (the centre in ln f, where such bins are equally spaced).
  double centre(std::size_t k) const {
    return logarithmic ? std::sqrt(edges[k] * edges[k + 1]) : 0.5 * (edges[k] + edges[k + 1]);
  }
};

/// Histogram of `values` normalised to a probability density (see Histogram).
/// Throws InputError: empty sample, non-finite value, bins = 0, min ≥ max (including a
/// single-valued sample with an automatic range), logarithmic bins with min ≤ 0 or with no
/// positive value.
Histogram pdf(const std::vector<double>& values, const BinSpec& spec = {});

/// Empirical cumulative distribution: the distinct values, increasing, and
/// probability[k] = P(X ≤ values[k]) = (number of samples ≤ values[k]) / n. Ties are merged,
/// so the last probability is exactly 1. Throws InputError: empty sample, non-finite value.
struct Cdf {
  std::vector<double> values;
  std::vector<double> probability;
};
Cdf cdf(const std::vector<double>& values);

/// A sample divided by a reference: values[k] = input[k] / reference.
struct Normalised {
  std::vector<double> values;
  double reference = 0;
};

/// Divides by the sample mean ⟨f⟩ (physics.md §7: f/⟨f⟩; σ_yy/⟨σ_yy⟩). The mean may be
/// negative (compressive stresses with tension positive): the normalised values of the
/// dominant sign are then positive. Throws InputError: empty sample, non-finite value, or
/// |⟨f⟩| ≤ 1e-12·⟨|f|⟩ (a mean that cancels: split by sign first).
Normalised normalise_by_mean(const std::vector<double>& values);

/// Divides by a given reference force or stress (e.g. the largest capillary force κR for wet
/// packings, physics.md §5). Throws InputError: reference zero or not finite, non-finite value.
Normalised normalise_by(const std::vector<double>& values, double reference);

/// The two ranges of a signed sample (compression positive, as ContactNetwork's normal
/// force): compressive = the values > 0; tensile = |f| of the values < 0; exact zeros are
/// only counted (they belong to neither range).
struct SignSplit {
  std::vector<double> compressive;
  std::vector<double> tensile;  // magnitudes, > 0
  std::size_t zero = 0;
};
SignSplit split_by_sign(const std::vector<double>& values);

/// The values whose label equals `wanted` (e.g. node stresses of one phase: labels is the
/// lattice's node_phase, wanted NodePhase::matrix). Throws InputError if the sizes differ.
template <class Label>
std::vector<double> select_where(const std::vector<double>& values,
                                 const std::vector<Label>& labels, const Label& wanted) {
  require_input(values.size() == labels.size(), "select_where: " + std::to_string(values.size()) +
                                                    " values but " + std::to_string(labels.size()) +
                                                    " labels; expected one label per value");
  std::vector<double> selected;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (labels[k] == wanted) selected.push_back(values[k]);
  return selected;
}

/// Component (i, j) of each tensor, e.g. σ_yy of the node stresses: (1, 1).
template <int dim>
std::vector<double> tensor_component(const std::vector<Mat<dim>>& tensors, int i, int j);

/// |f_t| of each contact of a network.
template <int dim>
std::vector<double> tangential_force_magnitudes(const ContactNetwork<dim>& network);

}  // namespace forcechain::analysis
