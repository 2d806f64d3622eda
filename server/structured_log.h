// The server's log: spdlog's default logger "cave-server" on stderr, as human-readable
// text or as one JSON object per line (--log-format json, for log collectors).
//
// JSON lines look like
//   {"time":"2026-12-15T16:10:00.123456Z","level":"info","logger":"cave-server",
//    "msg":"connection_closed connection=7 requests=3 ...","event":"connection_closed",
//    "connection":7,"requests":3,...}
// on one line: every ordinary spdlog call gives time, level, logger and msg; LogEvent
// adds "event" and its fields as members, so collectors need not parse msg. Text lines
// keep spdlog's default pattern with msg as shown.
//
// Thread safety: InstallLogger once at start-up before other threads log; LogEvent
// from any thread (the logger is synchronous, so an event's fields are formatted on
// the calling thread).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <spdlog/formatter.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

namespace cave {

enum class LogFormat { kText, kJson };

// "text" or "json"; false for anything else.
bool ParseLogFormat(const std::string& name, LogFormat* format);

// Replaces spdlog's default logger with "cave-server" on stderr in `format`.
void InstallLogger(LogFormat format);

// Logs `event` with `fields` (a JSON object of scalars) at `level`: in text as
// "event key=value ...", in JSON with the fields as members of the line.
void LogEvent(spdlog::level::level_enum level, std::string_view event,
              const nlohmann::ordered_json& fields);

// The JSON line formatter (exposed for tests: format a log_msg and parse the line).
class JsonLogFormatter : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override;
  std::unique_ptr<spdlog::formatter> clone() const override;
};

}  // namespace cave
