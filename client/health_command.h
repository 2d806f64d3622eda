// `cave-client health`: the server's health answer, as the cluster's probes ask it
// (docker/README.md shows where it is used).
//
//   cave-client health --server HOST:PORT [--timeout-ms 2000]
//
// Connects, sends Hello, waits for WorldInfo, sends a Ping with a fresh nonce and waits
// for the Pong carrying that nonce, all within one deadline of --timeout-ms from the
// start. That proves what a balancer or an orchestrator needs to know: the server
// accepts (a draining server has closed its listener), takes this client (a full one
// answers Hello with a fatal Error), speaks this protocol, and its I/O threads answer.
// It requests no chunks on purpose: generation is slow and shared with the players, and
// a liveness probe must not fail (and get the replica restarted) because the workers
// are busy.
#pragma once

namespace cave {

// Returns 0 and prints `ok <world name> generator <N>` on stdout if every step finished
// in time; 1 with the reason on stderr for no connection, a timeout, an Error or Goodbye
// from the server, another protocol version, or a Pong with the wrong nonce; 2 for bad
// arguments.
int RunHealthCommand(int argc, char** argv, int first);

}  // namespace cave
