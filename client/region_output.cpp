#include "client/region_output.h"

#include <cstdio>
#include <fstream>

#include "client/render/mesh_renderer.h"
#include "client/render/png_writer.h"
#include "common/mesh/mesh_writer.h"

namespace cave {

std::string HashHex(uint64_t hash) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

void AddOutputFlags(CliArgs* args, const std::string& stats_help) {
  args->AddValue("out", "write the welded mesh: PLY, or OBJ if FILE ends in .obj");
  args->AddValue("png", "render the welded region to a PNG file");
  args->AddValue("view",
                 "the --png viewpoint: inside (from the cave's air) | above (from outside "
                 "and above, every cave in view) | cutaway (the same, the near half cut "
                 "away in a block of rock) (inside)");
  args->AddValue("stats", stats_help);
}

Expected<RegionOutputPaths> OutputPathsOf(const CliArgs& args) {
  RegionOutputPaths paths;
  paths.mesh = args.Value("out");
  paths.png = args.Value("png");
  paths.stats = args.Value("stats");
  const std::string view = args.Value("view").value_or("inside");
  if (view == "above") {
    paths.view = RegionOutputPaths::View::kAbove;
  } else if (view == "cutaway") {
    paths.view = RegionOutputPaths::View::kCutaway;
  } else if (view != "inside") {
    return Unexpected("--view must be inside, above or cutaway, got '" + view + "'");
  }
  return paths;
}

AssembledRegion AssembleRegion(const std::vector<RegionChunk>& chunks, double voxel_size) {
  AssembledRegion out;
  std::vector<const ChunkMesh*> meshes;
  meshes.reserve(chunks.size());
  for (const RegionChunk& c : chunks) {
    meshes.push_back(c.mesh);
    out.chunks_with_surface += !c.mesh->empty();
    const ChunkKey& k = c.mesh->key;
    std::string name = std::to_string(k.x) + "," + std::to_string(k.y) + "," + std::to_string(k.z);
    if (k.level != 0) name += "@" + std::to_string(k.level);
    out.chunk_hashes[name] = HashHex(c.hash);
  }
  out.report = ValidateRegion(meshes, voxel_size);
  out.welded = WeldChunks(meshes, voxel_size);
  return out;
}

std::string ValidationSummary(const RegionReport& report, bool complete) {
  char line[256];
  std::snprintf(line, sizeof line,
                "validation: %s (interior open edges %zu, outer open edges %zu, non-manifold "
                "edges %zu)",
                !complete           ? "INCOMPLETE"
                : report.seamless() ? "seamless"
                                    : "BROKEN SEAMS",
                report.interior_open_edges, report.outer_open_edges, report.mesh.nonmanifold_edges);
  return line;
}

void AddRegionStats(const AssembledRegion& region, nlohmann::ordered_json* stats) {
  nlohmann::ordered_json& j = *stats;
  const RegionReport& r = region.report;
  j["chunks_with_surface"] = region.chunks_with_surface;
  j["triangles"] = region.welded.mesh.triangles.size();
  j["vertices"] = region.welded.mesh.positions.size();
  j["seamless"] = r.seamless();
  j["interior_open_edges"] = r.interior_open_edges;
  j["outer_open_edges"] = r.outer_open_edges;
  j["nonmanifold_edges"] = r.mesh.nonmanifold_edges;
  j["interior_nonmanifold_vertices"] = r.interior_nonmanifold_vertices;
  j["normal_mismatches"] = r.normal_mismatches;
  j["degenerate_triangles"] = r.mesh.degenerate_triangles;
  j["duplicate_triangles"] = r.mesh.duplicate_triangles;
  j["chunk_hashes"] = region.chunk_hashes;
}

Status WriteRegionFiles(const AssembledRegion& region, const RegionOutputPaths& paths,
                        const glm::dvec3& inside) {
  std::string failures;
  const Mesh& mesh = region.welded.mesh;
  if (paths.mesh) {
    if (Status written = WriteMesh(mesh, *paths.mesh); !written) failures += written.error() + "\n";
  }
  if (paths.png) {
    RenderOptions view = RegionViewOptions(mesh, inside);
    if (paths.view == RegionOutputPaths::View::kAbove) {
      view.camera = OverviewCamera(mesh);
      view.cutaway = false;
    } else if (paths.view == RegionOutputPaths::View::kCutaway) {
      view.camera = CutawayCamera(mesh);
      view.cutaway = true;
    }
    const Status written = WritePng(RenderMesh(mesh, view), *paths.png);
    if (!written) failures += written.error() + "\n";
  }
  if (failures.empty()) return OkStatus();
  failures.pop_back();
  return Unexpected(failures);
}

Status WriteJsonFile(const std::string& path, const nlohmann::ordered_json& json) {
  std::ofstream f(path);
  f << json.dump(2) << "\n";
  if (!f) return Unexpected("cannot write " + path);
  return OkStatus();
}

}  // namespace cave
