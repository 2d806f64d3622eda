#include "client/region_generation.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

namespace cave {

GeneratedRegion GenerateRegion(const WorldField& field, const std::vector<CoverChunk>& keys,
                               int threads, bool progress) {
  assert(threads >= 1);
  const auto start = std::chrono::steady_clock::now();
  GeneratedRegion out;
  out.chunks.resize(keys.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex finish_mutex;
  auto finish = start;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (size_t i = next++; i < keys.size(); i = next++) {
        out.chunks[i] = GenerateChunk(field, keys[i].key, keys[i].coarser_mask);
        ++done;
      }
      const auto now = std::chrono::steady_clock::now();
      const std::lock_guard<std::mutex> lock(finish_mutex);
      finish = std::max(finish, now);
    });
  }
  while (progress && done.load() < keys.size()) {
    std::fprintf(stderr, "\rgenerating: %zu / %zu chunks", done.load(), keys.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (auto& th : pool) th.join();
  if (progress) std::fprintf(stderr, "\rgenerating: %zu / %zu chunks\n", keys.size(), keys.size());
  out.seconds = std::chrono::duration<double>(finish - start).count();
  return out;
}

RegionGenerationStats SumGenerationStats(const std::vector<GeneratedChunk>& chunks) {
  RegionGenerationStats out;
  ChunkStats& total = out.total;
  for (const GeneratedChunk& c : chunks) {
    const ChunkStats& st = c.stats;
    total.classify.voxels += st.classify.voxels;
    total.classify.classified_voxels += st.classify.classified_voxels;
    total.classify.voxel_samples += st.classify.voxel_samples;
    total.classify.noise_samples += st.classify.noise_samples;
    total.stone_pass.components_counted += st.stone_pass.components_counted;
    total.air_pass.components_counted += st.air_pass.components_counted;
    total.wall += st.wall;
    total.cpu += st.cpu;
    if (!c.mesh.empty()) out.surface_cpu_ms.push_back(1e3 * st.cpu.Total());
  }
  std::sort(out.surface_cpu_ms.begin(), out.surface_cpu_ms.end());
  return out;
}

}  // namespace cave
