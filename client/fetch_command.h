// `cave-client fetch`: stream a region of the world from a cave-server, check every
// chunk, weld and validate the region and write it; exits non-zero if anything fails.
//
//   cave-client fetch --server HOST:PORT (--box X0 Y0 Z0 X1 Y1 Z1 | --sphere X Y Z R)
//                     [--lod D1,D2,...] [--focus X,Y,Z]
//                     [--out FILE.ply] [--png FILE] [--stats FILE.json] [--timeout S]
//
// --lod asks for a level-of-detail cover of the region (common/chunk/lod_cover.h): level
// i + 1 may begin D(i+1) metres from the focus (--focus, default the region's centre).
// The cover's chunks, of mixed levels and each with its coarser mask, are checked,
// welded and validated like a plain region's; the report counts the chunks per level.
//
// One connection, one Hello, one RegionRequest, streamed by FetchStream (fetch_stream.h).
// Every message is judged by the request's RegionReceiver, the checks every client
// shares: a chunk's hash is XXH3-64 of its canonical bytes, they decode to the announced
// key, chunk size and generator version, and the chunks received are exactly the
// region's (common/protocol/region_chunks.h, the rule the server and `generate` share).
// The tail (region_output.h) welds them in key order, so the mesh written is the one
// `cave-client generate` writes for the same box.
#pragma once

namespace cave {

// Returns 0 on success, 2 for bad arguments, 1 for any failure after that: no
// connection, a server Error or Goodbye, a timeout (the server silent for --timeout
// seconds), a chunk failing a check, a missing or extra chunk, a region that is not
// seamless, or an output that could not be written.
int RunFetchCommand(int argc, char** argv, int first);

}  // namespace cave
