#include "mesh/lattice_geometry.h"
