// `cave-client model`: generate one unchunked cave model (thesis chapters 3-5) and write
// its mesh, statistics and picture.
#pragma once

namespace cave {

// Runs the subcommand on argv[first..argc). Returns the process exit code: 0 on
// success, 2 for bad arguments (with a message on stderr), 1 if writing an output
// failed or the mesh failed validation.
int RunModelCommand(int argc, char** argv, int first);

}  // namespace cave
