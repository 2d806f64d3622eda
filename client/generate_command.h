// `cave-client generate`: generate every chunk of the world that meets a box, offline,
// weld them, validate the seams and write one mesh.
//
//   cave-client generate --box X0 Y0 Z0 X1 Y1 Z1 [--world default|FILE] [--threads N]
//                        [--lod D1,D2,...] [--focus X,Y,Z]
//                        [--out FILE.ply] [--png FILE] [--stats FILE.json] [--quiet]
//
// With --lod, the level-of-detail cover a server answers for the same flags (each chunk
// made for its coarser mask), so `fetch --lod` and `generate --lod` give the same hashes.
//
// The chunks are the ones a server answers for the same box (common/protocol/
// region_chunks.h: clipped to the world's bounds; a box beyond the world's reach is
// refused), made on a pool of threads (region_generation.h), then welded, validated and
// written by the tail `fetch` shares (region_output.h).
#pragma once

namespace cave {

// Returns 0 on success, 2 for bad arguments, a bad world or a refused box, 1 if an
// output could not be written or the welded region failed validation.
int RunGenerateCommand(int argc, char** argv, int first);

}  // namespace cave
