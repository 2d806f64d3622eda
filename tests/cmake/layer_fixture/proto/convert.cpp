#include "cave/world.pb.h"
#include "common/world/world_spec.h"
#include "server/session.h"  // forbidden: proto is below the server
