#include "cave/world.pb.h"  // forbidden: common/ never includes generated protobuf headers
#include "common/octree/octree.h"
