#pragma once
// Geometric packings (physics.md §1): random sequential addition (loose) and sequential
// deposition (dense, contact-connected, no dynamics).
#include <cstddef>

#include "core/packing.h"
#include "core/progress.h"
#include "core/size_distribution.h"

namespace forcechain {

struct RandomSequentialAdditionParameters {
  SizeDistribution sizes;
  double target_solid_fraction = 0.5;             // stop when reached ...
  std::size_t max_particles = 0;                  // ... or when this many are placed (0: no limit)
  std::size_t max_consecutive_failures = 100000;  // ... or after this many rejected tries
};

/// Loose packing: particles of sizes drawn from the distribution placed one by one at random
/// positions inside the box, rejected if they overlap a placed one or cross the box faces
/// (non-periodic axes; on periodic axes centres are anywhere in [min, max) and overlaps are
/// checked with the nearest image). Sizes are drawn in advance (until their volume reaches
/// the target, or max_particles of them) and placed largest first, which reaches higher
/// fractions than drawing as one goes; the result lists the particles in placement order.
/// A particle that fails max_consecutive_failures times ends the run (reported, not an
/// error): the packing then holds fewer particles than drawn.
/// Overlap checks use a hierarchical cell grid (one level per factor 2 in size), so each
/// try costs O(1) whatever the size ratio. Throws InputError for an invalid distribution,
/// a particle larger than a non-periodic extent, or a periodic extent below 2·d_max.
template <int dim>
Packing<dim> random_sequential_addition(const Box<dim>& box,
                                        const RandomSequentialAdditionParameters& p,
                                        RandomStream& random,
                                        const Reporter& reporter = Reporter(true));

struct SequentialDepositionParameters {
  SizeDistribution sizes;
  std::size_t particles = 1000;
  double width = 0;     // box width W (x) [m]; 0: chosen from the expected solid fraction
                        // (0.8 for disks, 0.58 for spheres) so the heap is as high as wide
  double depth = 0;     // 3D: box depth D (y) [m]; 0: chosen likewise (W and D both 0: a
                        // cubic heap; one given: the other is the expected height). 2D: 0.
  double trim_top = 0;  // cut the rough, mounded top: box top at S − trim_top·d_max, with S the
                        // LOWEST point of the heap's surface (minimum over columns d_max wide of
                        // the highest particle top); particles whose centre lies above it are
                        // dropped (those kept may stick out by less than a radius). 0: no cut,
                        // the box top is the heap's highest point.
};

/// Dense packing by sequential deposition (physics.md §1), with gravity along the last axis
/// (−y in 2D, −z in 3D: forcechain's vertical, that of the lattice's bottom and top and of MD).
/// 2D: each disk, of a diameter drawn from the distribution, enters at a random
/// x ∈ [r, W − r] above the heap, falls along −y to its first contact (a placed disk, the
/// floor y = 0, or a side wall x = 0, x = W), then rolls downhill keeping that contact until
/// it touches a second support. It is stable when gravity lies in the cone of the two contact
/// normals (for supports below the centre: the centre's x lies between the two support
/// points; the floor alone holds a disk; a wall holds it with a disk on the other side).
/// Otherwise it rolls on (or falls from) the support that lets it move downhill, the lower one
/// when both do, until stable.
/// 3D: each sphere enters at a random (x, y) ∈ [r, W − r] × [r, D − r], falls to its first
/// contact (a placed sphere, the floor, a side wall x = 0, W or y = 0, D), rolls down the
/// great circle of that support, then about the axis of two supports, until it rests on
/// three whose normals' cone holds gravity (supports below the centre: its vertical pierces
/// the triangle of support points; the floor alone holds it; walls are supports). At every
/// step it takes the steepest descent that enters no support, keeping the supports that push
/// (core/sphere_deposition.h), so it rolls on from a pair or falls when unstable.
/// Exact circle–circle (circle–sphere) tangency in closed form, no dynamics; a column grid of
/// the placed particles keeps it O(N). The result is in placement order, box [0, W] × [0, H]
/// in 2D, [0, W] × [0, D] × [0, H] in 3D, H the heap's top or the trimmed top. Throws InputError
/// for an invalid distribution, a width or depth below d_max, a negative trim, or a depth in 2D.
template <int dim>
Packing<dim> sequential_deposition(const SequentialDepositionParameters& p, RandomStream& random,
                                   const Reporter& reporter = Reporter(true));

}  // namespace forcechain
