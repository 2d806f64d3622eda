// cave-server: streams the chunks of a cave world to clients over TCP (the protocol is
// proto/cave/protocol.proto).
//
//   cave-server [--world default|FILE] [--host 127.0.0.1] [--port 7777] [--threads N]
//               [--cache-mb M] [--config FILE] [--log-level LEVEL]
//
// Prints `listening on HOST:PORT` (the real port for --port 0) once it accepts, and on
// SIGINT/SIGTERM shuts down gracefully and prints `stats {JSON}` (server_stats.h), both
// on stdout; logs go to stderr. Exit status: 0 after a shutdown, 2 for bad arguments, a
// bad config or a bad world, 1 if it cannot listen.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/world/world.h"
#include "proto/protobuf_logging.h"
#include "proto/world_spec_convert.h"
#include "server/server.h"
#include "server/server_config.h"

namespace {

void PrintUsage() {
  std::puts(
      "usage: cave-server [FLAGS]\n"
      "  --world default|FILE  the world to serve (a WorldSpec in protobuf text format)\n"
      "  --host ADDRESS        address to listen on (127.0.0.1)\n"
      "  --port N              TCP port, 0 for any free one (7777)\n"
      "  --threads N           generation workers, 0 for one per core (0)\n"
      "  --cache-mb M          budget of the chunk cache in MiB (256)\n"
      "  --config FILE         limits as `key = value` lines (server/server_config.h)\n"
      "  --log-level LEVEL     trace|debug|info|warn|error|critical|off (info)\n"
      "Runs until SIGINT or SIGTERM.");
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "cave-server: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  cave::SilenceProtobufLogging();
  // Flags that set config keys, applied after the config file so that they win.
  const std::pair<const char*, const char*> kConfigFlags[] = {{"--host", "host"},
                                                              {"--port", "port"},
                                                              {"--threads", "worker_threads"},
                                                              {"--cache-mb", "cache_mb"}};
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string world_name = "default", config_path, log_level = "info";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      PrintUsage();
      return 0;
    }
    if (arg == "--version") {
      std::printf("cave-server %s\n", CAVE_VERSION);
      return 0;
    }
    if (i + 1 >= argc) return Fail("unknown argument or missing value: '" + arg + "' (see --help)");
    const std::string value = argv[++i];
    bool known = false;
    for (const auto& [flag, key] : kConfigFlags) {
      if (arg == flag) {
        overrides.emplace_back(key, value);
        known = true;
      }
    }
    if (arg == "--world") {
      world_name = value;
    } else if (arg == "--config") {
      config_path = value;
    } else if (arg == "--log-level") {
      log_level = value;
    } else if (!known) {
      return Fail("unknown argument '" + arg + "' (see --help)");
    }
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("cave-server"));
  const spdlog::level::level_enum level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    return Fail("unknown log level '" + log_level + "'");
  }
  spdlog::set_level(level);

  cave::ServerConfig config;
  std::string error;
  if (!config_path.empty() && !cave::LoadServerConfigFile(config_path, &config, &error)) {
    return Fail(error);
  }
  for (const auto& [key, value] : overrides) {
    if (!cave::SetServerConfigValue(key, value, &config, &error)) return Fail(error);
  }

  const auto spec = cave::LoadWorldSpec(world_name, &error);
  if (!spec) return Fail(error);
  auto world = cave::World::Build(*spec, &error);
  if (!world) return Fail(error);

  cave::Server server(config, *world);
  if (!server.Listen(&error)) {
    std::fprintf(stderr, "cave-server: %s\n", error.c_str());
    return 1;
  }
  std::printf("listening on %s:%u\n", config.host.c_str(), static_cast<unsigned>(server.port()));
  std::fflush(stdout);
  const std::string stats = server.Run();
  std::printf("stats %s\n", stats.c_str());
  std::fflush(stdout);
  return 0;
}
