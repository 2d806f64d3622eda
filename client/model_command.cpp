#include "client/model_command.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "client/render/mesh_renderer.h"
#include "client/render/png_writer.h"
#include "common/mesh/mesh_validation.h"
#include "common/mesh/mesh_writer.h"
#include "common/model/cave_model.h"

namespace cave {
namespace {

CliArgs ModelFlags() {
  CliArgs args;
  args.AddValue("foundation", "sphere | box (default sphere)");
  args.AddValue("depth", "octree depth D, the root counting as 1: 2^(D-1) voxels a side (7)");
  args.AddValue("noise", "perlin | simplex (perlin)");
  args.AddValue("frequency", "noise periods across the model (6)");
  args.AddValue("octaves", "fractal octaves, 1..16 (5)");
  args.AddValue("bias", "bias b of the distribution function, 0 < b < 1 (0.05)");
  args.AddValue("seed", "world seed, a whole number (1)");
  args.AddValue("smooth-iterations", "Laplacian smoothing passes K, 0 = blocky (4)");
  args.AddValue("lambda", "share a vertex keeps per pass, 0..1 (0.5)");
  args.AddSwitch("no-patch", "smooth without patching T-junctions (shows the cracks)");
  args.AddSwitch("stalactites",
                 "add stalactites and stalagmites (chapter 5) with believable defaults");
  args.AddValue("normals", "inverse-area (thesis eq. 4.2) | area (inverse-area)");
  args.AddValue("out", "write the mesh: PLY (binary), or OBJ if FILE ends in .obj");
  args.AddValue("stats", "write statistics as JSON");
  args.AddValue("png", "render a picture of the model to a PNG file");
  args.AddValue("view", "picture viewpoint: cutaway | inside (cutaway)");
  args.AddSwitch("wireframe", "draw the triangle edges over the shaded picture");
  args.AddSwitch("quiet", "print nothing but errors");
  args.AddSwitch("help", "show this help");
  return args;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "cave-client model: %s\n", message.c_str());
  return 2;
}

Status ParseParams(const CliArgs& args, ModelParams* p) {
  if (auto f = args.Value("foundation")) {
    if (*f == "sphere") {
      p->foundation = FoundationKind::kSphere;
    } else if (*f == "box") {
      p->foundation = FoundationKind::kBox;
    } else {
      return Unexpected("--foundation must be sphere or box, got '" + *f + "'");
    }
  }
  if (auto k = args.Value("noise")) {
    const auto kind = ParseNoiseKind(*k);
    if (!kind) {
      return Unexpected("--noise must be perlin or simplex, got '" + *k + "'");
    }
    p->noise.kind = *kind;
  }
  if (auto w = args.Value("normals")) {
    if (*w == "inverse-area") {
      p->normals = NormalWeighting::kInverseArea;
    } else if (*w == "area") {
      p->normals = NormalWeighting::kArea;
    } else {
      return Unexpected("--normals must be inverse-area or area, got '" + *w + "'");
    }
  }
  for (const Status& read :
       {Assign(args.GetInt("depth", p->depth), &p->depth),
        Assign(args.GetDouble("frequency", p->noise.frequency), &p->noise.frequency),
        Assign(args.GetInt("octaves", p->noise.octaves), &p->noise.octaves),
        Assign(args.GetDouble("bias", p->bias), &p->bias),
        Assign(args.GetUint64("seed", p->noise.seed), &p->noise.seed),
        Assign(args.GetInt("smooth-iterations", p->smooth_iterations), &p->smooth_iterations),
        Assign(args.GetDouble("lambda", p->lambda), &p->lambda)}) {
    if (!read) return Unexpected(read.error());
  }
  p->patch = !args.Has("no-patch");

  if (auto v = args.Value("view"); v && *v != "cutaway" && *v != "inside") {
    return Unexpected("--view must be cutaway or inside, got '" + *v + "'");
  }
  if (Status problem = CheckModelParams(*p); !problem) return problem;
  // After the check, so that the depth is known to be sane.
  if (args.Has("stalactites")) {
    p->speleothems =
        DefaultSpeleothemParams(static_cast<double>(1 << (p->depth - 1)), p->noise.seed);
  }
  return OkStatus();
}

nlohmann::ordered_json StatsJson(const ModelParams& p, const ModelStats& s, const MeshReport& r) {
  nlohmann::ordered_json j;
  j["foundation"] = p.foundation == FoundationKind::kSphere ? "sphere" : "box";
  j["noise"] = std::string(NoiseKindName(p.noise.kind));
  j["frequency"] = p.noise.frequency;
  j["octaves"] = p.noise.octaves;
  j["bias"] = p.bias;
  j["seed"] = p.noise.seed;
  j["smooth_iterations"] = p.smooth_iterations;
  j["lambda"] = p.lambda;
  j["patch"] = p.patch;
  j["depth"] = s.depth;
  j["voxels"] = s.voxels;
  j["samples"] = s.samples;
  j["noise_samples"] = s.noise_samples;
  j["octree_lookups"] = s.octree_lookups;
  j["octree_nodes"] = s.octree_nodes;
  j["leaf_nodes"] = s.leaf_nodes;
  j["inside_boundary_nodes"] = s.inside_boundary_nodes;
  j["outside_boundary_nodes"] = s.outside_boundary_nodes;
  j["floating_rock_voxels_removed"] = s.floating_rock_voxels_removed;
  j["air_pocket_voxels_filled"] = s.air_pocket_voxels_filled;
  j["boundary_faces"] = s.boundary_faces;
  j["boundary_face_area"] = s.boundary_face_area;
  j["triangles_before_patch"] = s.triangles_before_patch;
  j["tjunctions_split"] = s.tjunctions_split;
  j["alternating_edge_splits"] = s.alternating_edge_splits;
  j["stalactites"] = s.stalactites;
  j["vertices"] = s.vertices;
  j["triangles"] = s.triangles;
  j["open_edges"] = r.open_edges;
  j["nonmanifold_edges"] = r.nonmanifold_edges;
  j["nonmanifold_vertices"] = r.nonmanifold_vertices;
  j["inconsistent_edges"] = r.inconsistent_edges;
  j["degenerate_triangles"] = r.degenerate_triangles;
  j["duplicate_triangles"] = r.duplicate_triangles;
  j["components"] = r.components.size();
  j["euler_characteristic"] = r.euler_characteristic;
  j["closed_manifold"] = r.closed_manifold();
  j["has_cave"] = s.has_cave;
  j["seconds"] = s.seconds;
  j["seconds_by_phase"] = {{"octree", s.seconds_octree},
                           {"flood_fill", s.seconds_fill},
                           {"mesh", s.seconds_mesh},
                           {"smooth_and_normals", s.seconds_smooth}};
  return j;
}

}  // namespace

int RunModelCommand(int argc, char** argv, int first) {
  CliArgs args = ModelFlags();
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Fail(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client model [FLAGS]\n\n%s", args.Help().c_str());
    return 0;
  }
  ModelParams params;
  if (const Status parsed = ParseParams(args, &params); !parsed) return Fail(parsed.error());
  const bool quiet = args.Has("quiet");

  const CaveModel model = GenerateModel(params);
  const ModelStats& s = model.stats;
  const MeshReport report = ValidateMesh(model.mesh);
  if (!quiet) {
    std::printf(
        "model: depth %d (%d^3 voxels), %llu samples, %llu octree nodes\n"
        "  boundary nodes: %llu inside, %llu outside; floating rock removed %llu voxels, "
        "air pockets filled %llu voxels\n"
        "  mesh: %llu vertices, %llu triangles (%llu before patching, %llu T-junctions split)\n"
        "  validation: %s (open edges %zu, non-manifold edges %zu, non-manifold vertices %zu)\n"
        "  %.3f s\n",
        s.depth, 1 << (s.depth - 1), static_cast<unsigned long long>(s.samples),
        static_cast<unsigned long long>(s.octree_nodes),
        static_cast<unsigned long long>(s.inside_boundary_nodes),
        static_cast<unsigned long long>(s.outside_boundary_nodes),
        static_cast<unsigned long long>(s.floating_rock_voxels_removed),
        static_cast<unsigned long long>(s.air_pocket_voxels_filled),
        static_cast<unsigned long long>(s.vertices), static_cast<unsigned long long>(s.triangles),
        static_cast<unsigned long long>(s.triangles_before_patch),
        static_cast<unsigned long long>(s.tjunctions_split),
        report.closed_manifold() ? "closed oriented 2-manifold" : "NOT a closed manifold",
        report.open_edges, report.nonmanifold_edges, report.nonmanifold_vertices, s.seconds);
    if (!s.has_cave) std::printf("  note: no air reached from the core: the model is solid rock\n");
  }
  int status = 0;
  if (auto out = args.Value("out")) {
    if (const Status written = WriteMesh(model.mesh, *out); !written) {
      std::fprintf(stderr, "cave-client model: %s\n", written.error().c_str());
      status = 1;
    } else if (!quiet) {
      std::printf("  wrote %s\n", out->c_str());
    }
  }
  if (auto path = args.Value("stats")) {
    std::ofstream f(*path);
    f << StatsJson(params, s, report).dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "cave-client model: cannot write %s\n", path->c_str());
      status = 1;
    } else if (!quiet) {
      std::printf("  wrote %s\n", path->c_str());
    }
  }
  if (auto path = args.Value("png")) {
    RenderOptions options;
    options.wireframe = args.Has("wireframe");
    if (args.Value("view").value_or("cutaway") == "inside") {
      // Near the floor toward one side of the cave around the foundation's core (where
      // the air seed is), looking back across it: from the core itself every wall is
      // about equally far, which shows no depth.
      const double c = 0.5 * (1 << (params.depth - 1));
      options.camera = CaveInteriorCamera(model.mesh, glm::dvec3(c));
      options.cutaway = false;
    } else {
      options.camera = CutawayCamera(model.mesh);
    }
    if (const Status written = WritePng(RenderMesh(model.mesh, options), *path); !written) {
      std::fprintf(stderr, "cave-client model: %s\n", written.error().c_str());
      status = 1;
    } else if (!quiet) {
      std::printf("  wrote %s\n", path->c_str());
    }
  }
  return status;
}

}  // namespace cave
