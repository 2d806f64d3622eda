#include <png.h>
#include "common/mesh/mesh.h"
