#include <xxhash.h>
#include "common/chunk/chunk_key.h"
#include "common/surface/boundary_mesh.h"
#include "common/world/world.h"
