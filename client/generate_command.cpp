#include "client/generate_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/region_arg.h"
#include "client/region_generation.h"
#include "client/region_output.h"
#include "common/chunk/chunk_generator.h"
#include "common/protocol/region_chunks.h"
#include "common/protocol/world_info.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

// Far more than any region a person would generate offline at once, far less than
// what would exhaust memory (a chunk mesh is tens of kilobytes).
constexpr uint64_t kMaxChunks = 50000;

int Usage(const std::string& message) {
  std::fprintf(stderr, "cave-client generate: %s\n", message.c_str());
  return 2;
}

int Failure(const std::string& message) {
  std::fprintf(stderr, "cave-client generate: %s\n", message.c_str());
  return 1;
}

struct GenerateOptions {
  protocol::RegionRequest request;  // a box
  std::string world = "default";
  int threads = 1;
  bool quiet = false;
  RegionOutputPaths outputs;
};

// The options of argv[first..argc), or std::nullopt when --help was asked for (and
// printed); fails with the reason for bad arguments.
Expected<std::optional<GenerateOptions>> ParseOptions(int argc, char** argv, int first) {
  Expected<RegionArgs> split = SplitRegionArg(argc, argv, first, /*allow_sphere=*/false);
  if (!split) return Unexpected(split.error());
  CliArgs args;
  args.AddValue("world", "default | FILE (a WorldSpec in protobuf text format) (default)");
  args.AddValue("threads", "worker threads, 1..256 (hardware concurrency)");
  AddLodFlags(&args);
  AddOutputFlags(&args, "write statistics as JSON");
  args.AddSwitch("quiet", "print nothing but errors");
  args.AddSwitch("help", "show this help");
  if (Status parsed = args.Parse(static_cast<int>(split->rest.size()), split->rest.data(), 1);
      !parsed) {
    return Unexpected(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf(
        "usage: cave-client generate --box X0 Y0 Z0 X1 Y1 Z1 [FLAGS]\n"
        "  --box X0 Y0 Z0 X1 Y1 Z1   world box in metres; every chunk meeting it (within the\n"
        "                            world's bounds, as the server answers) is generated\n%s",
        args.Help().c_str());
    return std::optional<GenerateOptions>();
  }
  if (!split->region) return Unexpected("--box X0 Y0 Z0 X1 Y1 Z1 is required");
  GenerateOptions o;
  o.request = RequestOf(*split->region, 1);
  o.world = args.Value("world").value_or("default");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Expected<int> threads = args.GetInt("threads", hw);
  if (!threads) return Unexpected(threads.error());
  o.threads = *threads;
  if (o.threads < 1 || o.threads > 256) return Unexpected("--threads must be between 1 and 256");
  o.quiet = args.Has("quiet");
  o.outputs = OutputPathsOf(args);
  if (Status lod = ReadLodFlags(args, &o.request); !lod) return Unexpected(lod.error());
  return std::optional<GenerateOptions>(std::move(o));
}

// The --stats figures of generation itself.
void AddGenerationStats(const RegionGenerationStats& sums, double chunk_voxels,
                        nlohmann::ordered_json* stats) {
  nlohmann::ordered_json& j = *stats;
  const ChunkStats& total = sums.total;
  j["samples_per_voxel"] = static_cast<double>(total.classify.voxel_samples) / chunk_voxels;
  j["noise_samples_per_voxel"] = static_cast<double>(total.classify.noise_samples) / chunk_voxels;
  j["stone_components_flipped"] = total.stone_pass.components_counted;
  j["air_components_flipped"] = total.air_pass.components_counted;
  j["classified_voxels_per_voxel"] =
      static_cast<double>(total.classify.classified_voxels) / chunk_voxels;
  // The CPU time the generating threads spent per chunk voxel (ns_per_voxel, the wall
  // time, is the caller's: it knows the region's generation seconds).
  j["cpu_ns_per_voxel"] = 1e9 * total.cpu.Total() / chunk_voxels;
  const std::vector<double>& ms = sums.surface_cpu_ms;
  j["p50_cpu_ms_per_surface_chunk"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
  const auto phases = [](const PhaseSeconds& p) {
    return nlohmann::ordered_json{
        {"classify", p.classify}, {"cleanup", p.cleanup},           {"octree", p.octree},
        {"mesh", p.mesh},         {"smooth_and_normals", p.smooth}, {"encode_and_hash", p.encode}};
  };
  j["seconds_by_phase"] = phases(total.wall);
  j["cpu_seconds_by_phase"] = phases(total.cpu);
}

}  // namespace

int RunGenerateCommand(int argc, char** argv, int first) {
  Expected<std::optional<GenerateOptions>> parsed = ParseOptions(argc, argv, first);
  if (!parsed) return Usage(parsed.error());
  if (!*parsed) return 0;  // --help
  const GenerateOptions& o = **parsed;

  const Expected<WorldSpec> spec = LoadWorldSpec(o.world);
  if (!spec) return Usage(spec.error());
  const auto startup = std::chrono::steady_clock::now();
  const Expected<World> world = World::Build(*spec);
  if (!world) return Usage(world.error());
  const WorldField field(*world);
  const double startup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - startup).count();

  // The chunks by the server's rule (clipped to the world, common/protocol/region_chunks.h),
  // welded in key order as `fetch` welds them.
  const protocol::WorldInfo info = protocol::DescribeWorld(*world);
  protocol::RegionChunks region_keys = protocol::ChunksOfRequest(o.request, info, kMaxChunks);
  if (!region_keys.ok()) return Usage(region_keys.message);
  // In key order (as fetch welds them), each with its coarser mask (0 without --lod).
  std::vector<CoverChunk> keys = std::move(region_keys.chunks);
  std::sort(keys.begin(), keys.end(),
            [](const CoverChunk& a, const CoverChunk& b) { return a.key < b.key; });

  const auto start = std::chrono::steady_clock::now();
  const GeneratedRegion generated = GenerateRegion(field, keys, o.threads, !o.quiet);
  std::vector<RegionChunk> chunks;
  for (const GeneratedChunk& c : generated.chunks) chunks.push_back({&c.mesh, c.hash});
  const AssembledRegion region = AssembleRegion(chunks, info.voxel_size);
  const double seconds =  // generation, welding and validation
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RegionGenerationStats sums = SumGenerationStats(generated.chunks);
  // Chunk voxels only: the halo is shared work and would double count.
  const int s = world->spec().chunk_size;
  const double chunk_voxels = std::max(1.0, static_cast<double>(keys.size()) * s * s * s);
  if (!o.quiet) {
    std::printf(
        "generate: %zu chunks (%llu with surface), %zu triangles, %.2f s (%d threads)\n"
        "  samples per chunk voxel: %.3f (noise %.3f)\n"
        "  cleanup (H = %d): %llu stone components and %llu air components flipped\n  %s\n",
        keys.size(), static_cast<unsigned long long>(region.chunks_with_surface),
        region.welded.mesh.triangles.size(), generated.seconds, o.threads,
        static_cast<double>(sums.total.classify.voxel_samples) / chunk_voxels,
        static_cast<double>(sums.total.classify.noise_samples) / chunk_voxels,
        world->spec().cleanup_extent,
        static_cast<unsigned long long>(sums.total.stone_pass.components_counted),
        static_cast<unsigned long long>(sums.total.air_pass.components_counted),
        ValidationSummary(region.report).c_str());
  }
  int status = region.report.seamless() ? 0 : 1;
  if (Status written = WriteRegionFiles(region, o.outputs, InsideOf(o.request)); !written) {
    status = Failure(written.error());
  }
  if (o.outputs.stats) {
    nlohmann::ordered_json j;
    j["world"] = world->spec().name;
    j["seed"] = world->spec().seed;
    j["generator_version"] = kGeneratorVersion;
    j["chunks"] = keys.size();
    j["cleanup_extent"] = world->spec().cleanup_extent;
    j["threads"] = o.threads;
    j["seconds"] = seconds;
    j["startup_seconds"] = startup_seconds;
    j["generation_seconds"] = generated.seconds;
    // Generation only (no start-up, validation or welding), wall time over all threads.
    j["ns_per_voxel"] = 1e9 * generated.seconds / chunk_voxels;
    AddGenerationStats(sums, chunk_voxels, &j);
    AddRegionStats(region, &j);
    if (Status written = WriteJsonFile(*o.outputs.stats, j); !written)
      status = Failure(written.error());
  }
  return status;
}

}  // namespace cave
