#include "server/structured_log.h"

#include <ctime>

#include <spdlog/sinks/stdout_color_sinks.h>

namespace cave {
namespace {

// The event being logged on this thread: LogEvent sets it around its spdlog call, and
// the formatter, which runs inside that call (synchronous logger), adds its members.
thread_local const nlohmann::ordered_json* t_event_fields = nullptr;
thread_local std::string_view t_event_name;

std::string Utc(std::chrono::system_clock::time_point t) {
  const auto us =
      std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(us / 1000000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[40];
  const size_t n = std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  return std::string(buffer, n) + "." + fmt::format("{:06d}", us % 1000000) + "Z";
}

}  // namespace

bool ParseLogFormat(const std::string& name, LogFormat* format) {
  if (name == "text") {
    *format = LogFormat::kText;
  } else if (name == "json") {
    *format = LogFormat::kJson;
  } else {
    return false;
  }
  return true;
}

void InstallLogger(LogFormat format) {
  auto logger = spdlog::stderr_color_mt("cave-server");
  if (format == LogFormat::kJson) {
    logger->set_formatter(std::make_unique<JsonLogFormatter>());
  }
  spdlog::set_default_logger(std::move(logger));
}

void LogEvent(spdlog::level::level_enum level, std::string_view event,
              const nlohmann::ordered_json& fields) {
  if (!spdlog::should_log(level)) return;
  std::string text(event);
  for (const auto& [key, value] : fields.items()) {
    text +=
        " " + key + "=" +
        (value.is_string() ? value.get<std::string>()
                           : value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  t_event_fields = &fields;
  t_event_name = event;
  spdlog::log(level, "{}", text);
  t_event_fields = nullptr;
}

void JsonLogFormatter::format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) {
  nlohmann::ordered_json line;
  line["time"] = Utc(msg.time);
  const auto level = spdlog::level::to_string_view(msg.level);
  line["level"] = std::string(level.data(), level.size());
  line["logger"] = std::string(msg.logger_name.data(), msg.logger_name.size());
  line["msg"] = std::string(msg.payload.data(), msg.payload.size());
  if (t_event_fields) {
    line["event"] = std::string(t_event_name);
    for (const auto& [key, value] : t_event_fields->items()) {
      if (!line.contains(key)) line[key] = value;
    }
  }
  // Client text reaches the log only through bounded, printable strings, but a bad
  // byte must never throw here: replace it.
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  dest.append(text.data(), text.data() + text.size());
  dest.push_back('\n');
}

std::unique_ptr<spdlog::formatter> JsonLogFormatter::clone() const {
  return std::make_unique<JsonLogFormatter>();
}

}  // namespace cave
