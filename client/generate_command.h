// `cave-client generate`: generate every chunk of the world that meets a box, offline,
// weld them, validate the seams and write one mesh.
#pragma once

namespace cave {

// Returns 0 on success, 2 for bad arguments or a bad world, 1 if an output could not
// be written or the welded region failed validation.
int RunGenerateCommand(int argc, char** argv, int first);

}  // namespace cave
