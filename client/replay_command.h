// `cave-client record` and `cave-client replay`: deterministic-seed replay tests.
//
//   cave-client record --server HOST:PORT [--pattern walk|random|hotspot] [--seed S]
//                      [--clients 1] [--requests K] [--radius R] --manifest FILE
//   cave-client replay --server HOST:PORT --manifest FILE
//
// `record` walks one simulated client (the path of `cave-client load`'s client 0 with
// the same --pattern, --seed and --radius: MovePattern seed HashCombine(S, 0), one step
// per kLoadStepInterval, first request at spawn) through K view regions, one at a time
// and with no held list, so every chunk of every region arrives, and writes the world,
// the requests and every chunk's hash (replay_manifest.h). `replay` sends the same
// requests in order to any server and stops at the first difference: another world
// (generator version, seed, voxel or chunk size), a missing or extra chunk or a
// different hash, naming the request and the chunk. Both check every chunk as `load`
// does (chunk_check.h, key in the region, no duplicates).
#pragma once

namespace cave {

// Returns 0 on success, 2 for bad arguments or an unreadable manifest, 1 for a failure
// after that (connection, server error, a chunk failing a check, a difference).
int RunRecordCommand(int argc, char** argv, int first);
int RunReplayCommand(int argc, char** argv, int first);

}  // namespace cave
