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
  double target_solid_fraction = 0.5;  // stop when reached ...
  std::size_t max_particles = 0;       // ... or when this many are placed (0: no limit)
  std::size_t max_consecutive_failures = 100000;  // ... or after this many rejected tries
};

/// Loose packing: particles of sizes drawn from the distribution placed one by one at random
/// positions inside the box, rejected if they overlap a placed one or cross the box faces
/// (non-periodic axes). Sizes are drawn in advance and placed largest first, which reaches
/// higher fractions than drawing as one goes.
template <int dim>
Packing<dim> random_sequential_addition(const Box<dim>& box, const RandomSequentialAdditionParameters& p,
                                        RandomStream& random, const Reporter& reporter = Reporter(true));

struct SequentialDepositionParameters {
  SizeDistribution sizes;
  std::size_t particles = 1000;
  double width = 0;  // box width (x); 0: chosen so the heap is about square
};

/// Dense packing: each particle enters at a random x above the heap, falls along −y, and
/// rolls over the particles it meets until it rests on two supports (particles, the floor
/// y = 0 or the side walls x = 0, x = width) that hold it stably under gravity. The box
/// height is the top of the heap. 2D only for now (3D throws InputError).
template <int dim>
Packing<dim> sequential_deposition(const SequentialDepositionParameters& p, RandomStream& random,
                                   const Reporter& reporter = Reporter(true));

}  // namespace forcechain
