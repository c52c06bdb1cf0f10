#include "core/packing_generation.h"
