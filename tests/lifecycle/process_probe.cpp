#include "tests/lifecycle/process_probe.h"

#include <dirent.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace cave::test {
namespace {

std::string ProcDir(pid_t pid) {
  return "/proc/" + std::to_string(pid);
}

// The inodes of `pid`'s sockets (fd links read "socket:[INODE]"); false if unreadable.
bool SocketInodes(pid_t pid, std::set<uint64_t>* inodes) {
  const std::string dir = ProcDir(pid) + "/fd";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return false;
  while (const dirent* e = ::readdir(d)) {
    char target[128];
    const std::string path = dir + "/" + e->d_name;
    const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    const std::string link(target, static_cast<size_t>(n));
    if (link.rfind("socket:[", 0) == 0) inodes->insert(std::stoull(link.substr(8)));
  }
  ::closedir(d);
  return true;
}

}  // namespace

int CountTcpSockets(pid_t pid, TcpState state) {
  std::set<uint64_t> inodes;
  if (!SocketInodes(pid, &inodes)) return -1;
  int count = 0;
  // The tables are per network namespace; the process's own view is under its /proc.
  for (const char* table : {"/net/tcp", "/net/tcp6"}) {
    std::ifstream f(ProcDir(pid) + table);
    std::string line;
    std::getline(f, line);  // header
    while (std::getline(f, line)) {
      // sl local rem st tx:rx tr:when retrnsmt uid timeout inode ...
      std::istringstream s(line);
      std::string sl, local, remote, st, queues, timer, retransmits, uid, timeout;
      uint64_t inode = 0;
      s >> sl >> local >> remote >> st >> queues >> timer >> retransmits >> uid >> timeout >> inode;
      if (!s) continue;
      if (std::stoi(st, nullptr, 16) == static_cast<int>(state) && inodes.count(inode)) ++count;
    }
  }
  return count;
}

int CountOpenFds(pid_t pid) {
  DIR* d = ::opendir((ProcDir(pid) + "/fd").c_str());
  if (!d) return -1;
  int n = 0;
  while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
  ::closedir(d);
  return n;
}

double CpuSeconds(pid_t pid) {
  std::ifstream f(ProcDir(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  // The command name is in parentheses and may hold spaces: fields count from the last ')'.
  const size_t paren = stat.rfind(')');
  if (paren == std::string::npos) return -1;
  std::istringstream s(stat.substr(paren + 2));
  std::string field;
  uint64_t utime = 0, stime = 0;
  // After the name: state(3) ppid pgrp session tty_nr tpgid flags minflt cminflt majflt
  // cmajflt utime(14) stime(15).
  for (int i = 3; i <= 13 && s >> field; ++i) {
  }
  s >> utime >> stime;
  if (!s) return -1;
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

uint64_t RssBytes(pid_t pid) {
  std::ifstream f(ProcDir(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

}  // namespace cave::test
