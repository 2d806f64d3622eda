#include "client/generate_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/render/mesh_renderer.h"
#include "client/render/png_writer.h"
#include "common/chunk/chunk_generator.h"
#include "common/chunk/chunk_weld.h"
#include "common/chunk/region.h"
#include "common/mesh/mesh_writer.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

// Far more than any region a person would generate offline at once, far less than
// what would exhaust memory (a chunk mesh is tens of kilobytes).
constexpr size_t kMaxChunks = 50000;

int Fail(const std::string& message) {
  std::fprintf(stderr, "cave-client generate: %s\n", message.c_str());
  return 2;
}

}  // namespace

int RunGenerateCommand(int argc, char** argv, int first) {
  // --box takes six numbers: collect them before the flag parser sees the rest.
  std::vector<char*> rest;
  double box[6] = {0, 0, 0, 0, 0, 0};
  bool have_box = false;
  for (int i = first; i < argc; ++i) {
    if (std::string(argv[i]) == "--box") {
      if (i + 6 >= argc) return Fail("--box needs six numbers: X0 Y0 Z0 X1 Y1 Z1");
      for (int k = 0; k < 6; ++k) {
        char* end = nullptr;
        box[k] = std::strtod(argv[i + 1 + k], &end);
        if (end == argv[i + 1 + k] || *end != '\0' || !std::isfinite(box[k])) {
          return Fail(std::string("--box expects finite numbers, got '") + argv[i + 1 + k] + "'");
        }
      }
      have_box = true;
      i += 6;
      continue;
    }
    rest.push_back(argv[i]);
  }
  CliArgs args;
  args.AddValue("world", "default | FILE (a WorldSpec in protobuf text format) (default)");
  args.AddValue("threads", "worker threads, 1..256 (hardware concurrency)");
  args.AddValue("out", "write the welded mesh: PLY, or OBJ if FILE ends in .obj");
  args.AddValue("stats", "write statistics as JSON");
  args.AddValue("png", "render the welded region to a PNG file");
  args.AddSwitch("quiet", "print nothing but errors");
  args.AddSwitch("help", "show this help");
  rest.insert(rest.begin(), argv[0]);
  if (const Status parsed = args.Parse(static_cast<int>(rest.size()), rest.data(), 1); !parsed) {
    return Fail(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf(
        "usage: cave-client generate --box X0 Y0 Z0 X1 Y1 Z1 [FLAGS]\n"
        "  --box X0 Y0 Z0 X1 Y1 Z1   world box in metres; every chunk meeting it is generated\n%s",
        args.Help().c_str());
    return 0;
  }
  if (!have_box) return Fail("--box X0 Y0 Z0 X1 Y1 Z1 is required");
  const auto spec = LoadWorldSpec(args.Value("world").value_or("default"));
  if (!spec) return Fail(spec.error());
  const auto startup = std::chrono::steady_clock::now();
  auto world = World::Build(*spec);
  if (!world) return Fail(world.error());
  const WorldField field(*world);
  const double startup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - startup).count();
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Expected<int> threads_flag = args.GetInt("threads", hw);
  if (!threads_flag) return Fail(threads_flag.error());
  const int threads = *threads_flag;
  if (threads < 1 || threads > 256) return Fail("--threads must be between 1 and 256");
  const bool quiet = args.Has("quiet");

  // The chunks meeting the box (common/chunk/region.h: the server streams the same set).
  const double vs = world->spec().voxel_size;
  const int s = world->spec().chunk_size;
  glm::dvec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::min(box[a], box[a + 3]);
    hi[a] = std::max(box[a], box[a + 3]);
    if (std::abs(lo[a]) > 1e7 || std::abs(hi[a]) > 1e7) {
      return Fail("--box coordinates beyond 10^7 m");
    }
  }
  const uint64_t count = ChunkRangeOfBox(lo, hi, vs, s).Count();
  if (count > kMaxChunks) {
    return Fail("the box meets " + std::to_string(count) + " chunks; the limit is " +
                std::to_string(kMaxChunks));
  }
  const std::vector<ChunkKey> keys = ChunksOfBox(lo, hi, vs, s);

  // Generate on a pool of workers, with progress.
  const auto start = std::chrono::steady_clock::now();
  std::vector<GeneratedChunk> chunks(keys.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex finish_mutex;
  auto finish = start;  // when the last worker ran out of chunks (not when we noticed)
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (size_t i = next++; i < keys.size(); i = next++) {
        chunks[i] = GenerateChunk(field, keys[i]);
        ++done;
      }
      const auto now = std::chrono::steady_clock::now();
      const std::lock_guard<std::mutex> lock(finish_mutex);
      finish = std::max(finish, now);
    });
  }
  while (!quiet && done.load() < keys.size()) {
    std::fprintf(stderr, "\rgenerating: %zu / %zu chunks", done.load(), keys.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (auto& th : pool) th.join();
  const double gen_seconds = std::chrono::duration<double>(finish - start).count();
  if (!quiet) std::fprintf(stderr, "\rgenerating: %zu / %zu chunks\n", keys.size(), keys.size());

  std::vector<const ChunkMesh*> meshes;
  for (const GeneratedChunk& c : chunks) meshes.push_back(&c.mesh);
  const RegionReport report = ValidateRegion(meshes, vs);
  const WeldedRegion welded = WeldChunks(meshes, vs);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  ChunkStats total;
  uint64_t non_empty = 0;
  std::vector<double> surface_ms;  // CPU milliseconds of each chunk with surface
  nlohmann::ordered_json hashes = nlohmann::ordered_json::object();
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
    non_empty += !c.mesh.empty();
    if (!c.mesh.empty()) surface_ms.push_back(1e3 * st.cpu.Total());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(c.hash));
    hashes[std::to_string(c.mesh.key.x) + "," + std::to_string(c.mesh.key.y) + "," +
           std::to_string(c.mesh.key.z)] = hex;
  }
  // Chunk voxels only: the halo is shared work and would double count.
  const double chunk_voxels = static_cast<double>(keys.size()) * s * s * s;
  const double samples_per_voxel = static_cast<double>(total.classify.voxel_samples) / chunk_voxels;
  if (!quiet) {
    std::printf(
        "generate: %zu chunks (%llu with surface), %zu triangles, %.2f s (%d threads)\n"
        "  samples per chunk voxel: %.3f (noise %.3f)\n"
        "  cleanup (H = %d): %llu stone components and %llu air components flipped\n"
        "  validation: %s (interior open edges %zu, outer open edges %zu, non-manifold edges "
        "%zu)\n",
        keys.size(), static_cast<unsigned long long>(non_empty), welded.mesh.triangles.size(),
        gen_seconds, threads, samples_per_voxel,
        static_cast<double>(total.classify.noise_samples) / chunk_voxels,
        world->spec().cleanup_extent,
        static_cast<unsigned long long>(total.stone_pass.components_counted),
        static_cast<unsigned long long>(total.air_pass.components_counted),
        report.seamless() ? "seamless" : "BROKEN SEAMS", report.interior_open_edges,
        report.outer_open_edges, report.mesh.nonmanifold_edges);
  }
  int status = report.seamless() ? 0 : 1;
  if (auto out = args.Value("out")) {
    if (const Status written = WriteMesh(welded.mesh, *out); !written) {
      std::fprintf(stderr, "cave-client generate: %s\n", written.error().c_str());
      status = 1;
    }
  }
  if (auto png = args.Value("png")) {
    const glm::dvec3 centre(0.5 * (box[0] + box[3]), 0.5 * (box[1] + box[4]),
                            0.5 * (box[2] + box[5]));
    if (const Status written =
            WritePng(RenderMesh(welded.mesh, RegionViewOptions(welded.mesh, centre)), *png);
        !written) {
      std::fprintf(stderr, "cave-client generate: %s\n", written.error().c_str());
      status = 1;
    }
  }
  if (auto path = args.Value("stats")) {
    nlohmann::ordered_json j;
    j["world"] = world->spec().name;
    j["seed"] = world->spec().seed;
    j["generator_version"] = kGeneratorVersion;
    j["chunks"] = keys.size();
    j["chunks_with_surface"] = non_empty;
    j["triangles"] = welded.mesh.triangles.size();
    j["vertices"] = welded.mesh.positions.size();
    j["samples_per_voxel"] = samples_per_voxel;
    j["noise_samples_per_voxel"] = static_cast<double>(total.classify.noise_samples) / chunk_voxels;
    j["cleanup_extent"] = world->spec().cleanup_extent;
    j["stone_components_flipped"] = total.stone_pass.components_counted;
    j["air_components_flipped"] = total.air_pass.components_counted;
    j["interior_open_edges"] = report.interior_open_edges;
    j["outer_open_edges"] = report.outer_open_edges;
    j["nonmanifold_edges"] = report.mesh.nonmanifold_edges;
    j["interior_nonmanifold_vertices"] = report.interior_nonmanifold_vertices;
    j["degenerate_triangles"] = report.mesh.degenerate_triangles;
    j["duplicate_triangles"] = report.mesh.duplicate_triangles;
    j["seamless"] = report.seamless();
    j["threads"] = threads;
    j["seconds"] = seconds;
    j["startup_seconds"] = startup_seconds;
    j["generation_seconds"] = gen_seconds;
    j["classified_voxels_per_voxel"] =
        static_cast<double>(total.classify.classified_voxels) / chunk_voxels;
    // Generation only (no start-up, validation or welding); wall time over all threads,
    // and the CPU time the generating threads spent, per chunk voxel.
    j["ns_per_voxel"] = 1e9 * gen_seconds / chunk_voxels;
    j["cpu_ns_per_voxel"] = 1e9 * total.cpu.Total() / chunk_voxels;
    std::sort(surface_ms.begin(), surface_ms.end());
    j["p50_cpu_ms_per_surface_chunk"] =
        surface_ms.empty() ? 0.0 : surface_ms[surface_ms.size() / 2];
    const auto phases = [](const PhaseSeconds& p) {
      return nlohmann::ordered_json{{"classify", p.classify},
                                    {"cleanup", p.cleanup},
                                    {"octree", p.octree},
                                    {"mesh", p.mesh},
                                    {"smooth_and_normals", p.smooth},
                                    {"encode_and_hash", p.encode}};
    };
    j["seconds_by_phase"] = phases(total.wall);
    j["cpu_seconds_by_phase"] = phases(total.cpu);
    j["chunk_hashes"] = hashes;
    std::ofstream f(*path);
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cave-client generate: cannot write %s\n", path->c_str());
      status = 1;
    }
  }
  return status;
}

}  // namespace cave
