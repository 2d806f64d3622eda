#include "common/noise/prng.h"
#include "common/world/world.h"  // forbidden: noise is below world
