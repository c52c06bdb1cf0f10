#include "lattice/bond_stiffness.h"
