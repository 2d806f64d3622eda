#include "common/protocol/world_info.h"

#include "common/chunk/coarse_band.h"

namespace cave::protocol {

WorldInfo DescribeWorld(const World& world) {
  const WorldSpec& spec = world.spec();
  WorldInfo info;
  info.generator_version = kGeneratorVersion;
  info.seed = spec.seed;
  info.voxel_size = spec.voxel_size;
  info.chunk_size = static_cast<uint32_t>(spec.chunk_size);
  info.bounds_min = world.bounds().lo;
  info.bounds_max = world.bounds().hi;
  info.spawn = world.spawn();
  info.world_name = spec.name;
  info.lod_supported = static_cast<bool>(LodSupported(spec));
  return info;
}

}  // namespace cave::protocol
