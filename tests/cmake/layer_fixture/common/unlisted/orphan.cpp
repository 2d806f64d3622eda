// forbidden: a folder that cmake/layers.cmake does not declare
#include "common/noise/prng.h"
