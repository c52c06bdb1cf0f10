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
  double width = 0;     // box width W (x) [m]; 0: chosen so the heap is about square, from
                        // the expected solid fraction 0.8
  double trim_top = 0;  // cut the rough, mounded top: box top at S − trim_top·d_max, with S the
                        // LOWEST point of the heap's surface (minimum over columns d_max wide of
                        // the highest disk top); particles whose centre lies above it are
                        // dropped (those kept may stick out by less than a radius). 0: no cut,
                        // the box top is the heap's highest point.
};

/// Dense packing (2D): each disk, of a diameter drawn from the distribution, enters at a
/// random x ∈ [r, W − r] above the heap, falls along −y to its first contact (a placed
/// disk, the floor y = 0, or a side wall x = 0, x = W), then rolls downhill keeping that
/// contact until it touches a second support. It is stable when gravity lies in the cone
/// of the two contact normals (for supports below the centre: the centre's x lies between
/// the two support points; the floor alone holds a disk; a wall holds it with a disk on the
/// other side). Otherwise it rolls on (or falls from) the support that lets it move
/// downhill, the lower one when both do, until stable. Exact circle–circle tangency, no
/// dynamics; a column grid of the placed disks keeps it O(N). The result is in placement
/// order, box x ∈ [0, W], y ∈ [0, H] (or the trimmed top). 3D throws InputError.
template <int dim>
Packing<dim> sequential_deposition(const SequentialDepositionParameters& p, RandomStream& random,
                                   const Reporter& reporter = Reporter(true));

}  // namespace forcechain
