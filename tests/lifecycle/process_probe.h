// What a process has left behind, read from /proc the way an operator would with ss
// and top: its TCP sockets by state, its open descriptors, its CPU time and RSS.
//
// Thread safety: pure reads of /proc; callable from any thread.
#pragma once

#include <sys/types.h>

#include <cstdint>

namespace cave::test {

// TCP states as /proc/net/tcp numbers them (include/net/tcp_states.h).
enum class TcpState : int { kEstablished = 1, kCloseWait = 8 };

// Sockets of process `pid` in `state` (IPv4 and IPv6), or -1 if /proc is unreadable.
int CountTcpSockets(pid_t pid, TcpState state);

// Open file descriptors of `pid`, or -1 if unreadable.
int CountOpenFds(pid_t pid);

// User + system CPU seconds `pid` has used so far, or -1 if unreadable.
double CpuSeconds(pid_t pid);

// Resident set size of `pid` in bytes, 0 if unreadable.
uint64_t RssBytes(pid_t pid);

}  // namespace cave::test
