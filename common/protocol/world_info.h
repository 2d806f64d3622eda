// What a WorldInfo says about a world itself (generator version, seed, voxel and chunk
// size, bounds, spawn, name, whether it serves levels of detail: LodSupported): the part the server announces and that offline tools
// (`cave-client generate`) need to apply the same region rule (region_chunks.h) without
// a server. Limits and encodings are a server's, and are left at their defaults.
//
// Thread safety: pure function.
#pragma once

#include "common/protocol/messages.h"
#include "common/world/world.h"

namespace cave::protocol {

WorldInfo DescribeWorld(const World& world);

}  // namespace cave::protocol
