#include "common/chunk/chunk_generator.h"

#include <memory>

#include "common/chunk/chunk_pipeline.h"

namespace cave {
namespace {

int FloorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

ChunkKey ChunkOfVoxel(const glm::ivec3& v, int chunk_size) {
  return {FloorDiv(v.x, chunk_size), FloorDiv(v.y, chunk_size), FloorDiv(v.z, chunk_size)};
}

VoxelGrid FinalChunkClassification(const WorldField& field, const ChunkKey& key) {
  ChunkPipeline pipeline(field);
  pipeline.Classify(key);
  pipeline.Cleanup();
  const int s = field.world().spec().chunk_size;
  VoxelGrid out(s, s, s, false);
  const glm::ivec3 off = key.Origin(s) - pipeline.window_origin();
  const VoxelGrid& w = pipeline.window();
  for (int z = 0; z < s; ++z)
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) out.Set(x, y, z, w.Get(x + off.x, y + off.y, z + off.z));
  return out;
}

GeneratedChunk GenerateChunk(const WorldField& field, const ChunkKey& key, uint32_t coarser_mask) {
  // One pipeline per thread: its buffers are reused from chunk to chunk, whatever field
  // they serve (Bind() takes the field's geometry afresh).
  thread_local std::unique_ptr<ChunkPipeline> pipeline;
  if (pipeline == nullptr) pipeline = std::make_unique<ChunkPipeline>(field);
  pipeline->Bind(field);
  pipeline->Run(key, coarser_mask);
  return pipeline->TakeResult();
}

}  // namespace cave
