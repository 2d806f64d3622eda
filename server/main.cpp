// cave-server: streams the chunks of a cave world to clients over TCP (the protocol is
// proto/cave/protocol.proto).
//
//   cave-server [--world default|FILE] [--host 127.0.0.1] [--port 7777] [--threads N]
//               [--cache-mb M] [--config FILE] [--log-level LEVEL] [--log-format text|json]
//               [--http-port N] [--http-host 127.0.0.1] [--web-root DIR]
//
// Prints `listening on HOST:PORT` (the real port for --port 0) once it accepts, then
// `http on HOST:PORT` if --http-port was given (server/http_listener.h: /metrics,
// /healthz, /readyz, the protocol over WebSocket at /ws and the browser viewer at /,
// from --web-root, by default the build's bundle of client/web), and on SIGINT/SIGTERM shuts down
// gracefully (the HTTP listener stays up, /readyz 503, until the drain is over) and prints `stats
// {JSON}` (server_stats.h), all on stdout; logs go to stderr (server/structured_log.h). Exit
// status: 0 after a shutdown, 2 for bad arguments, a bad config or a bad world, 1 if
// it cannot listen.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/world/world.h"
#include "proto/protobuf_logging.h"
#include "proto/world_spec_convert.h"
#include "server/http_listener.h"
#include "server/server.h"
#include "server/server_config.h"
#include "server/structured_log.h"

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
      "  --log-format FORMAT   text|json: json is one object per line (text)\n"
      "  --http-port N         serve /metrics, /healthz, /readyz over HTTP; 0 for any\n"
      "                        free port (off unless given)\n"
      "  --http-host ADDRESS   address of the HTTP listener (127.0.0.1)\n"
      "  --web-root DIR        the files the HTTP listener serves at / (the viewer;\n"
      "                        default: the build's bundle, " CAVE_DEFAULT_WEB_ROOT
      ")\n"
      "Runs until SIGINT or SIGTERM.");
}

// A whole number in 0..65535.
bool ParsePort(const std::string& text, uint32_t* port) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *port);
  return !text.empty() && ec == std::errc() && ptr == end && *port <= 65535;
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
  std::string world_name = "default", config_path, log_level = "info", log_format = "text";
  std::string http_host = "127.0.0.1", http_port, web_root = CAVE_DEFAULT_WEB_ROOT;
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
    } else if (arg == "--log-format") {
      log_format = value;
    } else if (arg == "--http-port") {
      http_port = value;
    } else if (arg == "--http-host") {
      http_host = value;
    } else if (arg == "--web-root") {
      web_root = value;
    } else if (!known) {
      return Fail("unknown argument '" + arg + "' (see --help)");
    }
  }

  cave::LogFormat format;
  if (!cave::ParseLogFormat(log_format, &format)) {
    return Fail("unknown log format '" + log_format + "' (text or json)");
  }
  uint32_t http_port_number = 0;
  if (!http_port.empty() && !ParsePort(http_port, &http_port_number)) {
    return Fail("bad --http-port '" + http_port + "' (0..65535)");
  }
  cave::InstallLogger(format);
  const spdlog::level::level_enum level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    return Fail("unknown log level '" + log_level + "'");
  }
  spdlog::set_level(level);

  cave::ServerConfig config;
  if (!config_path.empty()) {
    if (const cave::Status loaded = cave::LoadServerConfigFile(config_path, &config); !loaded) {
      return Fail(loaded.error());
    }
  }
  for (const auto& [key, value] : overrides) {
    if (const cave::Status set = cave::SetServerConfigValue(key, value, &config); !set) {
      return Fail(set.error());
    }
  }

  const auto spec = cave::LoadWorldSpec(world_name);
  if (!spec) return Fail(spec.error());
  auto world = cave::World::Build(*spec);
  if (!world) return Fail(world.error());

  cave::Server server(config, *world);
  if (const cave::Status listening = server.Listen(); !listening) {
    std::fprintf(stderr, "cave-server: %s\n", listening.error().c_str());
    return 1;
  }
  std::printf("listening on %s:%u\n", config.host.c_str(), static_cast<unsigned>(server.port()));
  std::unique_ptr<cave::HttpListener> http;
  if (!http_port.empty()) {
    http = std::make_unique<cave::HttpListener>(cave::HttpListener::Routes{
        [&server] { return server.MetricsText(); }, [&server] { return server.NotReady(); },
        [&server] { return server.NotAlive(); }, web_root,
        [&server](int fd) { return server.OpenWebSocket(fd); }});
    if (const cave::Status started =
            http->Start(http_host, static_cast<uint16_t>(http_port_number));
        !started) {
      std::fprintf(stderr, "cave-server: %s\n", started.error().c_str());
      return 1;
    }
    std::printf("http on %s:%u\n", http_host.c_str(), static_cast<unsigned>(http->port()));
  }
  std::fflush(stdout);
  const std::string stats = server.Run();
  if (http) http->Stop();  // after the drain: /readyz said 503 all through it
  std::printf("stats %s\n", stats.c_str());
  std::fflush(stdout);
  return 0;
}
