#include "client/generate_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/region_arg.h"
#include "client/region_generation.h"
#include "client/region_output.h"
#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_generator.h"
#include "common/chunk/lod_cover.h"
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
  protocol::RegionRequest request;  // a box (unset with --lod alone: the whole world)
  bool has_box = false;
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
  args.AddValue("lod",
                "D1,D2,...: a level-of-detail cover (common/chunk/lod_cover.h): level i "
                "may start at Di metres from the focus; without --box, the whole world");
  args.AddValue("focus", "X,Y,Z: the focus of --lod, metres (the world's spawn)");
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
  GenerateOptions o;
  if (split->region) {
    o.request = RequestOf(*split->region, 1);
    o.has_box = true;
  }
  if (Status lod = ReadLodFlags(args, &o.request); !lod) return Unexpected(lod.error());
  if (!o.has_box && !o.request.lod) return Unexpected("--box X0 Y0 Z0 X1 Y1 Z1 is required");
  o.world = args.Value("world").value_or("default");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Expected<int> threads = args.GetInt("threads", hw);
  if (!threads) return Unexpected(threads.error());
  o.threads = *threads;
  if (o.threads < 1 || o.threads > 256) return Unexpected("--threads must be between 1 and 256");
  o.quiet = args.Has("quiet");
  Expected<RegionOutputPaths> outputs = OutputPathsOf(args);
  if (!outputs) return Unexpected(outputs.error());
  o.outputs = std::move(*outputs);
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

// Per level of a cover: chunks, surface chunks, triangles, and the bytes a server would
// send (canonical and meshopt-encoded, chunk_codec.h).
nlohmann::ordered_json LevelStats(const std::vector<GeneratedChunk>& chunks) {
  struct Level {
    uint64_t chunks = 0, surface = 0, triangles = 0, raw_bytes = 0, meshopt_bytes = 0;
  };
  std::map<int, Level> levels;
  for (const GeneratedChunk& c : chunks) {
    Level& l = levels[c.mesh.key.level];
    ++l.chunks;
    l.surface += !c.mesh.empty();
    l.triangles += c.mesh.triangles.size();
    l.raw_bytes += c.bytes.size();
    l.meshopt_bytes += EncodeMesh(c.bytes, MeshEncoding::kMeshopt).size();
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [level, l] : levels) {
    out.push_back({{"level", level},
                   {"chunks", l.chunks},
                   {"surface_chunks", l.surface},
                   {"triangles", l.triangles},
                   {"triangles_per_surface_chunk",
                    l.surface == 0 ? 0.0 : static_cast<double>(l.triangles) / l.surface},
                   {"raw_bytes", l.raw_bytes},
                   {"meshopt_bytes", l.meshopt_bytes}});
  }
  return out;
}

}  // namespace

int RunGenerateCommand(int argc, char** argv, int first) {
  Expected<std::optional<GenerateOptions>> parsed = ParseOptions(argc, argv, first);
  if (!parsed) return Usage(parsed.error());
  if (!*parsed) return 0;  // --help
  GenerateOptions& o = **parsed;

  const Expected<WorldSpec> spec = LoadWorldSpec(o.world);
  if (!spec) return Usage(spec.error());
  const auto startup = std::chrono::steady_clock::now();
  const Expected<World> world = World::Build(*spec);
  if (!world) return Usage(world.error());
  const int s = world->spec().chunk_size;
  const WorldField field(*world);
  const double startup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - startup).count();

  // The chunks by the server's rule (clipped to the world, common/protocol/region_chunks.h),
  // welded in key order as `fetch` welds them; with --lod, the cover of that region (or
  // of the whole world) by the shared cover rule (common/chunk/lod_cover.h).
  const protocol::WorldInfo info = protocol::DescribeWorld(*world);
  if (!o.has_box) {  // --lod alone: the whole world, seen from the spawn by default
    o.request.kind = protocol::RegionRequest::Kind::kBox;
    o.request.box_min = info.bounds_min;
    o.request.box_max = info.bounds_max;
    if (!o.request.focus) o.request.focus = world->spawn();
  }
  protocol::RegionChunks region_keys = protocol::ChunksOfRequest(o.request, info, kMaxChunks);
  if (!region_keys.ok()) return Usage(region_keys.message);
  // In key order (as fetch welds them), each with its coarser mask (0 without --lod).
  std::vector<CoverChunk> chunk_list = std::move(region_keys.chunks);
  std::sort(chunk_list.begin(), chunk_list.end(),
            [](const CoverChunk& a, const CoverChunk& b) { return a.key < b.key; });
  std::vector<ChunkKey> keys;
  for (const CoverChunk& c : chunk_list) keys.push_back(c.key);

  const auto start = std::chrono::steady_clock::now();
  const GeneratedRegion generated = GenerateRegion(field, chunk_list, o.threads, !o.quiet);
  std::vector<RegionChunk> chunks;
  for (const GeneratedChunk& c : generated.chunks) chunks.push_back({&c.mesh, c.hash});
  const AssembledRegion region = AssembleRegion(chunks, info.voxel_size);
  const double seconds =  // generation, welding and validation
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RegionGenerationStats sums = SumGenerationStats(generated.chunks);
  // Chunk voxels only: the halo is shared work and would double count.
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
  const bool lod = o.request.lod.has_value();
  const nlohmann::ordered_json levels =
      lod ? LevelStats(generated.chunks) : nlohmann::ordered_json();
  if (!o.quiet && lod) {
    for (const auto& l : levels) {
      std::printf("  level %d: %llu chunks (%llu with surface), %llu triangles, %.2f MB meshopt\n",
                  l["level"].get<int>(), l["chunks"].get<unsigned long long>(),
                  l["surface_chunks"].get<unsigned long long>(),
                  l["triangles"].get<unsigned long long>(),
                  static_cast<double>(l["meshopt_bytes"].get<uint64_t>()) / 1e6);
    }
  }
  int status = region.report.seamless() ? 0 : 1;
  // A picture from the focus if given (a cover of the whole world: the spawn).
  const glm::dvec3 inside = InsideOf(o.request);
  if (Status written = WriteRegionFiles(region, o.outputs, inside); !written) {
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
    if (lod) {
      j["lod_level_start"] = *o.request.lod;
      j["levels"] = levels;
      // The chunks made next to coarser ones, by the names of chunk_hashes: the others are
      // the chunks a plain request of their level gets.
      nlohmann::ordered_json masks = nlohmann::ordered_json::object();
      for (const CoverChunk& c : chunk_list) {
        if (c.coarser_mask == 0) continue;
        const ChunkKey& k = c.key;
        std::string name =
            std::to_string(k.x) + "," + std::to_string(k.y) + "," + std::to_string(k.z);
        if (k.level != 0) name += "@" + std::to_string(k.level);
        masks[name] = c.coarser_mask;
      }
      j["coarser_masks"] = masks;
    }
    AddRegionStats(region, &j);
    if (Status written = WriteJsonFile(*o.outputs.stats, j); !written)
      status = Failure(written.error());
  }
  return status;
}

}  // namespace cave
