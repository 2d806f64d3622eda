// cave-server: for now it starts, states its versions and waits for SIGINT or SIGTERM,
// then exits 0. Streaming chunks over TCP arrives with the streaming issue.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string_view>

#include <spdlog/spdlog.h>
#include <asio/io_context.hpp>
#include <asio/signal_set.hpp>

namespace {

void PrintUsage() {
  std::puts(
      "usage: cave-server [--log-level trace|debug|info|warn|error]\n"
      "Starts the cave world server and runs until SIGINT or SIGTERM.");
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      PrintUsage();
      return 0;
    }
    if (arg == "--version") {
      std::printf("cave-server %s\n", CAVE_VERSION);
      return 0;
    }
    if (arg == "--log-level" && i + 1 < argc) {
      const auto level = spdlog::level::from_str(argv[++i]);
      if (level == spdlog::level::off && std::strcmp(argv[i], "off") != 0) {
        std::fprintf(stderr, "cave-server: unknown log level '%s'\n", argv[i]);
        return 2;
      }
      spdlog::set_level(level);
      continue;
    }
    std::fprintf(stderr, "cave-server: unknown argument '%s' (see --help)\n", argv[i]);
    return 2;
  }
  spdlog::info("cave-server {} starting", CAVE_VERSION);
  asio::io_context io;
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const std::error_code& ec, int signo) {
    if (!ec) spdlog::info("received signal {}, shutting down", signo);
    io.stop();
  });
  spdlog::info("ready; press Ctrl-C to stop");
  io.run();
  spdlog::info("cave-server stopped");
  return 0;
}
