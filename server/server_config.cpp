#include "server/server_config.h"

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <variant>

namespace cave {
namespace {

// One numeric key: the field and its accepted range (inclusive). The ranges keep every
// limit positive where zero would make the server useless, and below values at which
// arithmetic on them (bytes, milliseconds) could overflow.
struct NumericKey {
  const char* name;
  std::variant<uint32_t ServerConfig::*, uint64_t ServerConfig::*> field;
  uint64_t min, max;
};

constexpr uint64_t kMiB = 1ull << 20;

const NumericKey kNumericKeys[] = {
    {"port", &ServerConfig::port, 0, 65535},
    {"max_frame_bytes", &ServerConfig::max_frame_bytes, 256, 16 * kMiB},
    {"max_chunks_per_request", &ServerConfig::max_chunks_per_request, 1, 1000000},
    {"max_requests_in_flight", &ServerConfig::max_requests_in_flight, 1, 1024},
    {"max_chunks_in_flight", &ServerConfig::max_chunks_in_flight, 1, 65536},
    {"max_send_queue_bytes", &ServerConfig::max_send_queue_bytes, 1024, 1ull << 40},
    {"handshake_timeout_ms", &ServerConfig::handshake_timeout_ms, 10, 3600000},
    {"idle_timeout_ms", &ServerConfig::idle_timeout_ms, 10, 3600000},
    {"max_connections", &ServerConfig::max_connections, 1, 100000},
    {"cache_mb", &ServerConfig::cache_mb, 0, 1ull << 20},
    {"worker_threads", &ServerConfig::worker_threads, 0, 256},
    {"io_threads", &ServerConfig::io_threads, 1, 64},
    {"drain_timeout_ms", &ServerConfig::drain_timeout_ms, 0, 600000},
    {"close_timeout_ms", &ServerConfig::close_timeout_ms, 10, 600000},
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

Status SetServerConfigValue(const std::string& key, const std::string& value,
                            ServerConfig* config) {
  if (key == "host") {
    if (value.empty() || value.size() > 255) {
      return Unexpected("bad value for host: expected 1..255 characters");
    }
    config->host = value;
    return OkStatus();
  }
  for (const NumericKey& k : kNumericKeys) {
    if (key != k.name) continue;
    uint64_t v = 0;
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(value.data(), end, v);
    if (value.empty() || ec != std::errc() || ptr != end) {
      return Unexpected("bad value for " + key + ": '" + value + "' is not a whole number");
    }
    if (v < k.min || v > k.max) {
      return Unexpected("bad value for " + key + ": " + value + " is outside [" +
                        std::to_string(k.min) + ", " + std::to_string(k.max) + "]");
    }
    std::visit(
        [&](auto field) {
          config->*field = static_cast<std::remove_reference_t<decltype(config->*field)>>(v);
        },
        k.field);
    return OkStatus();
  }
  return Unexpected("unknown key '" + key + "'");
}

Status ParseServerConfigText(const std::string& text, ServerConfig* config) {
  std::istringstream in(text);
  std::string line;
  std::set<std::string> seen;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string content = Trim(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    const size_t eq = content.find('=');
    std::string why;
    if (eq == std::string::npos) {
      why = "expected 'key = value'";
    } else {
      const std::string key = Trim(content.substr(0, eq));
      if (!seen.insert(key).second) {
        why = "key '" + key + "' set twice";
      } else {
        if (Status set = SetServerConfigValue(key, Trim(content.substr(eq + 1)), config); !set) {
          why = set.error();
        }
      }
    }
    if (!why.empty()) {
      return Unexpected("line " + std::to_string(number) + ": " + why);
    }
  }
  return OkStatus();
}

Status LoadServerConfigFile(const std::string& path, ServerConfig* config) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    return Unexpected(path + ": cannot open");
  }
  std::string text;
  char buffer[4096];
  while (f.read(buffer, sizeof buffer) || f.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(f.gcount()));
    if (text.size() > kMiB) {
      return Unexpected(path + ": larger than 1 MiB");
    }
  }
  if (Status parsed = ParseServerConfigText(text, config); !parsed) return Prefixed(path, parsed);
  return OkStatus();
}

uint32_t WorkerThreads(const ServerConfig& config) {
  if (config.worker_threads > 0) return config.worker_threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

protocol::ServerLimits LimitsOf(const ServerConfig& config) {
  protocol::ServerLimits l;
  l.max_frame_bytes = config.max_frame_bytes;
  l.max_chunks_per_request = config.max_chunks_per_request;
  l.max_requests_in_flight = config.max_requests_in_flight;
  l.max_chunks_in_flight = config.max_chunks_in_flight;
  l.max_send_queue_bytes = config.max_send_queue_bytes;
  l.handshake_timeout_ms = config.handshake_timeout_ms;
  l.idle_timeout_ms = config.idle_timeout_ms;
  l.max_connections = config.max_connections;
  return l;
}

}  // namespace cave
