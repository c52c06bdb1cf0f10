#pragma once
// Single figures of a force or stress distribution (physics.md §7): fraction below the mean,
// position of the PDF's peak, fraction of tensile values. Pure functions; an empty sample
// (or a histogram without counts) throws forcechain::InputError, never returns NaN.
#include <vector>

#include "analysis/distributions.h"

namespace forcechain::analysis {

/// Fraction of the values strictly below their mean (for forces normalised by the mean: the
/// fraction f < 1, the "weak" network). Throws InputError: empty sample, non-finite value.
double fraction_below_mean(const std::vector<double>& values);

/// Which sign is tension.
enum class SignConvention {
  compression_positive,  // normal forces (ContactNetwork): f_n < 0 is tensile
  tension_positive       // stresses (node stress, particle stress, pressure): σ > 0 is tensile
};

/// Fraction of the values that are tensile under `convention` (zeros are neither).
/// Throws InputError: empty sample, non-finite value.
double fraction_tensile(const std::vector<double>& values,
                        SignConvention convention = SignConvention::compression_positive);

enum class PeakEstimate {
  densest_bin,  // centre of the densest bin (first of equal ones)
  parabolic     // vertex of the parabola through the densest bin and its two neighbours
};

/// Position of the PDF's maximum. densest_bin: Histogram::centre of the bin with the largest
/// density (the first one on ties). parabolic: a sub-bin estimate, the vertex of the
/// parabola through the densities of that bin and its neighbours at their centres (in ln f
/// for logarithmic bins), kept within the densest bin; it falls back to the bin centre when
/// the densest bin is the first or last one, or the three points are not concave.
/// Throws InputError if the histogram has no counts.
double pdf_peak_position(const Histogram& histogram,
                         PeakEstimate estimate = PeakEstimate::densest_bin);

}  // namespace forcechain::analysis
