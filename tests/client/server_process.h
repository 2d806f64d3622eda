// Child processes for the integration tests: the real cave-server and cave-client run
// as programs, every wait bounded.
//
// ChildProcess spawns a program (posix_spawn) with its stdout on a pipe the test reads
// line by line with a timeout and its stderr in a file; the destructor kills (SIGKILL)
// and reaps a child still running, so a failing test leaves neither strays nor zombies.
// ServerProcess starts cave-server on 127.0.0.1 with --port 0, learns the port from its
// `listening on 127.0.0.1:PORT` line (and, given --http-port, the HTTP port from its
// `http on 127.0.0.1:PORT` line), and stops it with SIGTERM, collecting its
// `stats {JSON}` line and exit code.
//
// Thread safety: each object belongs to one thread.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace cave::test {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// A file name for this test's outputs: CAVE_TEST_TMPDIR/Suite.Test.suffix (the
// directory is created).
inline std::string TestFile(const std::string& suffix) {
  std::filesystem::create_directories(CAVE_TEST_TMPDIR);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return std::string(CAVE_TEST_TMPDIR) + "/" + name + "." + suffix;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess() {
    Kill();
    if (out_fd_ >= 0) ::close(out_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Starts argv[0] (a path) with argv. stderr goes to `stderr_path` (truncated).
  bool Start(const std::vector<std::string>& argv, const std::string& stderr_path,
             std::string* error) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      *error = std::string("pipe: ") + std::strerror(errno);
      return false;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
      ::close(fds[0]);
      pid_ = -1;
      *error = "cannot start " + argv[0] + ": " + std::strerror(rc);
      return false;
    }
    out_fd_ = fds[0];
    return true;
  }

  // The next line of stdout (without the newline); std::nullopt on timeout or end of
  // output.
  std::optional<std::string> ReadLine(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      const size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      if (!Fill(deadline)) return std::nullopt;
    }
  }

  // All of stdout until the end of output (or the timeout).
  std::string ReadAll(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Fill(deadline)) {
    }
    return std::exchange(buffer_, {});
  }

  // The exit code (128 + signal if killed by one), waiting at most `timeout`.
  std::optional<int> Wait(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (pid_ > 0 && !status_) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (r < 0 || Clock::now() >= deadline) break;
      std::this_thread::sleep_for(milliseconds(5));
    }
    return status_;
  }

  void Signal(int signo) {
    if (pid_ > 0 && !status_) ::kill(pid_, signo);
  }

  // SIGKILL and reap, if still running.
  void Kill() {
    if (pid_ <= 0 || status_) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    status_ = 128 + SIGKILL;
  }

  pid_t pid() const { return pid_; }

 private:
  // Reads what is available before the deadline; false at end of output or timeout.
  bool Fill(Clock::time_point deadline) {
    if (out_fd_ < 0) return false;
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char chunk[4096];
    const ssize_t n = ::read(out_fd_, chunk, sizeof chunk);
    if (n <= 0) {
      ::close(out_fd_);
      out_fd_ = -1;
      return false;
    }
    buffer_.append(chunk, static_cast<size_t>(n));
    return true;
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::optional<int> status_;
};

struct ProgramResult {
  std::optional<int> exit_code;  // std::nullopt: killed at the timeout
  std::string out, err;
};

// Runs a program to its end within `timeout` (then kills it).
inline ProgramResult RunProgram(const std::vector<std::string>& argv, milliseconds timeout,
                                const std::string& stderr_path) {
  ProgramResult result;
  ChildProcess child;
  if (!child.Start(argv, stderr_path, &result.err)) return result;
  const auto deadline = Clock::now() + timeout;
  result.out = child.ReadAll(timeout);
  result.exit_code = child.Wait(
      std::max(milliseconds(0), std::chrono::duration_cast<milliseconds>(deadline - Clock::now())));
  child.Kill();
  result.err = ReadFile(stderr_path);
  return result;
}

// A field of /proc/PID/status in kB ("VmRSS", "VmHWM"), 0 if unreadable.
inline uint64_t ProcStatusKb(pid_t pid, const std::string& field) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stoull(line.substr(field.size() + 1));
  }
  return 0;
}

class ServerProcess {
 public:
  struct Stopped {
    std::optional<int> exit_code;
    nlohmann::json stats;  // the `stats {JSON}` line's object (null if none)
  };

  // Starts CAVE_SERVER_BIN --host 127.0.0.1 --port 0 followed by `flags`, and waits for
  // its `listening on` line. False with *error (and the server killed) otherwise. Its
  // log goes to TestFile(log_name + ".log").
  bool Start(const std::vector<std::string>& flags, std::string* error,
             const std::string& log_name = "server", milliseconds timeout = milliseconds(15000)) {
    log_path_ = TestFile(log_name + ".log");
    std::vector<std::string> argv = {CAVE_SERVER_BIN, "--host", "127.0.0.1", "--port", "0"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    if (!process_.Start(argv, log_path_, error)) return false;
    const std::optional<std::string> line = process_.ReadLine(timeout);
    const std::string prefix = "listening on 127.0.0.1:";
    if (!line || line->rfind(prefix, 0) != 0) {
      *error = "no '" + prefix + "PORT' line from cave-server (got '" + line.value_or("") +
               "'); its log:\n" + Log();
      process_.Kill();
      return false;
    }
    port_ = static_cast<uint16_t>(std::stoi(line->substr(prefix.size())));
    if (std::find(flags.begin(), flags.end(), "--http-port") != flags.end()) {
      const std::optional<std::string> http = process_.ReadLine(timeout);
      const std::string http_prefix = "http on 127.0.0.1:";
      if (!http || http->rfind(http_prefix, 0) != 0) {
        *error = "no '" + http_prefix + "PORT' line from cave-server (got '" + http.value_or("") +
                 "'); its log:\n" + Log();
        process_.Kill();
        return false;
      }
      http_port_ = static_cast<uint16_t>(std::stoi(http->substr(http_prefix.size())));
    }
    return port_ != 0;
  }

  // Sends SIGTERM (once): the server starts its graceful shutdown.
  void Terminate() {
    if (!terminated_) process_.Signal(SIGTERM);
    terminated_ = true;
  }

  // Terminate(), then the stats line and the exit code, all within `timeout`.
  Stopped Stop(milliseconds timeout = milliseconds(15000)) {
    Stopped out;
    const auto deadline = Clock::now() + timeout;
    Terminate();
    const std::string prefix = "stats ";
    while (auto line = process_.ReadLine(
               std::chrono::duration_cast<milliseconds>(deadline - Clock::now()))) {
      if (line->rfind(prefix, 0) == 0) {
        out.stats = nlohmann::json::parse(line->substr(prefix.size()), nullptr, false);
        break;
      }
    }
    out.exit_code = process_.Wait(std::max(
        milliseconds(0), std::chrono::duration_cast<milliseconds>(deadline - Clock::now())));
    process_.Kill();
    return out;
  }

  uint16_t port() const { return port_; }
  // The HTTP listener's port (0 unless started with --http-port).
  uint16_t http_port() const { return http_port_; }
  // Whether the process has exited (reaped), without waiting.
  bool Exited() { return process_.Wait(milliseconds(0)).has_value(); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return process_.pid(); }
  // The server's stderr (its log) so far.
  std::string Log() const { return ReadFile(log_path_); }

 private:
  ChildProcess process_;
  std::string log_path_;
  uint16_t port_ = 0;
  uint16_t http_port_ = 0;
  bool terminated_ = false;
};

}  // namespace cave::test
