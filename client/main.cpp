// cave-client: the reference client. Subcommands:
//   model  generate one cave model offline (thesis chapters 3-5)
//   info   summarise a world spec (built-in default or a file) as JSON
//   generate  generate the chunks of the world meeting a box, weld and validate them
//   fetch  stream a region from a cave-server, check every chunk, weld and validate it
//   load   many simulated game clients against a server, every chunk validated
//   record / replay  write a manifest of a client's requests and chunk hashes / check a
//          server against one
#include <cstdio>
#include <string_view>

#include "client/fetch_command.h"
#include "client/generate_command.h"
#include "client/health_command.h"
#include "client/info_command.h"
#include "client/load_command.h"
#include "client/model_command.h"
#include "client/replay_command.h"

namespace {

void PrintUsage() {
  std::puts(
      "usage: cave-client COMMAND [FLAGS]\n"
      "\n"
      "commands:\n"
      "  model      generate one cave model offline and write mesh, stats and picture\n"
      "  info       load a world spec (--world default|FILE) and print a JSON summary\n"
      "  generate   generate every chunk meeting a box, weld, validate, write mesh/stats/png\n"
      "  fetch      stream a region from a cave-server (--server HOST:PORT), check, weld,\n"
      "             validate, write mesh/stats/png\n"
      "  health     is a cave-server up? Hello, WorldInfo, Ping, Pong within --timeout-ms\n"
      "  load       run N simulated game clients against a server for S seconds, validate\n"
      "             every chunk, report throughput and latency (--json, --plot)\n"
      "  record     record one client's requests and every chunk hash into a manifest\n"
      "  replay     replay a manifest against a server; fail on the first difference\n"
      "\n"
      "cave-client COMMAND --help shows a command's flags.");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage();
    return 2;
  }
  const std::string_view command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    PrintUsage();
    return 0;
  }
  if (command == "--version") {
    std::printf("cave-client %s\n", CAVE_VERSION);
    return 0;
  }
  if (command == "model") return cave::RunModelCommand(argc, argv, 2);
  if (command == "info") return cave::RunInfoCommand(argc, argv, 2);
  if (command == "generate") return cave::RunGenerateCommand(argc, argv, 2);
  if (command == "fetch") return cave::RunFetchCommand(argc, argv, 2);
  if (command == "health") return cave::RunHealthCommand(argc, argv, 2);
  if (command == "load") return cave::RunLoadCommand(argc, argv, 2);
  if (command == "record") return cave::RunRecordCommand(argc, argv, 2);
  if (command == "replay") return cave::RunReplayCommand(argc, argv, 2);
  std::fprintf(stderr, "cave-client: unknown command '%s' (see cave-client --help)\n", argv[1]);
  return 2;
}
