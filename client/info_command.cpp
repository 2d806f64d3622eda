#include "client/info_command.h"

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "client/cli_args.h"
#include "common/world/world.h"
#include "proto/world_spec_convert.h"

namespace cave {
namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "cave-client info: %s\n", message.c_str());
  return 2;
}

nlohmann::ordered_json Vec3Json(const glm::dvec3& v) {
  return nlohmann::ordered_json::array({v.x, v.y, v.z});
}

}  // namespace

int RunInfoCommand(int argc, char** argv, int first) {
  CliArgs args;
  args.AddValue("world", "default | FILE: the built-in world or a text-format spec (default)");
  args.AddSwitch("help", "show this help");
  if (const Status parsed = args.Parse(argc, argv, first); !parsed) {
    return Fail(parsed.error() + " (see --help)");
  }
  if (args.Has("help")) {
    std::printf("usage: cave-client info [FLAGS]\n\n%s", args.Help().c_str());
    return 0;
  }
  const Expected<WorldSpec> spec = LoadWorldSpec(args.Value("world").value_or("default"));
  if (!spec) return Fail(spec.error());
  const Expected<World> world = World::Build(*spec);
  if (!world) return Fail(world.error());

  size_t chambers = 0;
  for (const WorldPrimitive& p : world->primitives()) chambers += p.chamber ? 1 : 0;
  nlohmann::ordered_json j;
  j["name"] = spec->name;
  j["seed"] = spec->seed;
  j["generator_version"] = kGeneratorVersion;
  j["voxel_size"] = spec->voxel_size;
  j["chunk_size"] = spec->chunk_size;
  j["bounds"] = {{"min", Vec3Json(world->bounds().lo)}, {"max", Vec3Json(world->bounds().hi)}};
  j["spawn"] = Vec3Json(world->spawn());
  j["primitives"] = world->primitives().size();
  j["chambers"] = chambers;
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace cave
