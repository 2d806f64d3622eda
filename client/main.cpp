// cave-client: the reference client. Subcommands:
//   model  generate one cave model offline (thesis chapters 3-5)
#include <cstdio>
#include <string_view>

#include "client/model_command.h"

namespace {

void PrintUsage() {
  std::puts(
      "usage: cave-client COMMAND [FLAGS]\n"
      "\n"
      "commands:\n"
      "  model      generate one cave model offline and write mesh, stats and picture\n"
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
  std::fprintf(stderr, "cave-client: unknown command '%s' (see cave-client --help)\n", argv[1]);
  return 2;
}
