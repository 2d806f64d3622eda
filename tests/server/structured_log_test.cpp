#include "server/structured_log.h"

#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

namespace cave {
namespace {

// A logger writing JSON lines into `out`, installed as the default for one test.
class JsonLog : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_ = spdlog::default_logger();
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out_);
    auto logger = std::make_shared<spdlog::logger>("cave-server", sink);
    logger->set_formatter(std::make_unique<JsonLogFormatter>());
    logger->set_level(spdlog::level::debug);
    spdlog::set_default_logger(logger);
  }
  void TearDown() override { spdlog::set_default_logger(previous_); }

  std::vector<nlohmann::json> Lines() const {
    std::vector<nlohmann::json> lines;
    std::istringstream in(out_.str());
    std::string line;
    while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }

  std::ostringstream out_;
  std::shared_ptr<spdlog::logger> previous_;
};

TEST_F(JsonLog, OrdinaryMessagesAreOneEscapedObjectPerLine) {
  spdlog::info("a \"quoted\"\nmessage with \\ and \x01");
  spdlog::warn("second");
  const auto lines = Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["msg"], "a \"quoted\"\nmessage with \\ and \x01");
  EXPECT_EQ(lines[0]["level"], "info");
  EXPECT_EQ(lines[0]["logger"], "cave-server");
  EXPECT_EQ(lines[0]["time"].get<std::string>().size(),
            std::string("2026-12-15T16:10:00.123456Z").size());
  EXPECT_FALSE(lines[0].contains("event"));
  EXPECT_EQ(lines[1]["level"], "warning");
}

TEST_F(JsonLog, EventsCarryTheirFieldsAsMembers) {
  LogEvent(spdlog::level::info, "connection_closed",
           {{"connection", 7}, {"bytes_out", 123456789012ull}, {"peer", "127.0.0.1:5"}});
  LogEvent(spdlog::level::trace, "filtered", {{"x", 1}});  // below the level: no line
  spdlog::info("plain after an event");
  const auto lines = Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["event"], "connection_closed");
  EXPECT_EQ(lines[0]["connection"], 7);
  EXPECT_EQ(lines[0]["bytes_out"], 123456789012ull);
  EXPECT_EQ(lines[0]["peer"], "127.0.0.1:5");
  EXPECT_EQ(lines[0]["msg"],
            "connection_closed connection=7 bytes_out=123456789012 peer=127.0.0.1:5");
  // The fields do not leak into the next line.
  EXPECT_FALSE(lines[1].contains("event"));
  EXPECT_FALSE(lines[1].contains("connection"));
}

TEST(LogFormat, Parses) {
  LogFormat f = LogFormat::kText;
  EXPECT_TRUE(ParseLogFormat("json", &f));
  EXPECT_EQ(f, LogFormat::kJson);
  EXPECT_TRUE(ParseLogFormat("text", &f));
  EXPECT_EQ(f, LogFormat::kText);
  EXPECT_FALSE(ParseLogFormat("JSON", &f));
}

}  // namespace
}  // namespace cave
