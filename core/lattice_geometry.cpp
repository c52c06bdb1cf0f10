#include "core/lattice_geometry.h"
