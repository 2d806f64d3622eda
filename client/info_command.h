// `cave-client info`: loads a world spec (the built-in "default" or a text-format file,
// proto/world_spec_convert.h), compiles it (World::Build) and prints a summary as JSON:
// name, seed, generator_version, voxel_size, chunk_size, bounds {min, max} and spawn in
// metres, and the number of primitives and chambers.
#pragma once

namespace cave {

// Runs the command on argv[first..argc). Returns the exit status: 0 on success, 2 for
// bad flags or a world that does not load or build (with a message on stderr).
int RunInfoCommand(int argc, char** argv, int first);

}  // namespace cave
