#include "server/metrics.h"

#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace cave {
namespace {

// The families of an exposition: name -> TYPE, and every sample line's metric name.
struct Parsed {
  std::map<std::string, std::string> types;
  std::map<std::string, int> helps;
  std::map<std::string, std::string> samples;  // "name{labels}" -> value
  std::string error;
};

Parsed Parse(const std::string& text) {
  Parsed p;
  std::istringstream in(text);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("# HELP ", 0) == 0) {
      ++p.helps[line.substr(7, line.find(' ', 7) - 7)];
    } else if (line.rfind("# TYPE ", 0) == 0) {
      std::istringstream t(line.substr(7));
      std::string name, type;
      t >> name >> type;
      if (p.types.count(name)) p.error += "family " + name + " declared twice; ";
      p.types[name] = type;
      current = name;
    } else {
      const size_t space = line.rfind(' ');
      const std::string series = line.substr(0, space);
      const std::string name = series.substr(0, series.find('{'));
      // A sample belongs to the family declared last (contiguous families).
      const bool ok = name == current || name == current + "_bucket" || name == current + "_sum" ||
                      name == current + "_count";
      if (!ok) p.error += "sample " + name + " outside its family " + current + "; ";
      p.samples[series] = line.substr(space + 1);
    }
  }
  return p;
}

class MetricsTest : public ::testing::Test {
 protected:
  MetricsTest() {
    world_.world_name = "test \"world\"";
    world_.seed = 42;
    world_.generator_version = 7;
    view_.stats = &stats_;
    view_.world = &world_;
  }
  ServerStats stats_;
  protocol::WorldInfo world_;
  MetricsView view_;
};

TEST_F(MetricsTest, EveryFamilyHasHelpAndTypeAndConventionalNames) {
  const Parsed p = Parse(RenderMetrics(view_));
  EXPECT_EQ(p.error, "");
  EXPECT_GE(p.types.size(), 25u);
  for (const auto& [name, type] : p.types) {
    EXPECT_EQ(p.helps.count(name), 1u) << name;
    EXPECT_EQ(name.rfind("cave_", 0), 0u) << name;
    const bool total = name.size() > 6 && name.substr(name.size() - 6) == "_total";
    EXPECT_EQ(total, type == "counter") << name << " is a " << type;
  }
  for (const char* family :
       {"cave_chunks_generated_total", "cave_cache_hits_total", "cave_cache_misses_total",
        "cave_cache_single_flight_joins_total", "cave_cache_evictions_total",
        "cave_connections_open", "cave_cache_bytes", "cave_jobs_queued", "cave_jobs_running",
        "cave_draining", "cave_build_info", "cave_chunk_generation_seconds",
        "cave_chunk_encode_seconds", "cave_region_latency_seconds",
        "cave_time_to_first_chunk_seconds", "cave_chunk_bytes_per_triangle",
        "cave_chunk_sent_bytes_total", "cave_errors_total", "cave_bad_frames_total"}) {
    EXPECT_EQ(p.types.count(family), 1u) << family;
  }
}

TEST_F(MetricsTest, ValuesComeFromTheStatisticsAndTheCache) {
  stats_.CountMessage(protocol::Ping{});
  stats_.CountMessage(protocol::Ping{});
  stats_.CountChunk(MeshEncoding::kRaw, 1000, 40);
  stats_.CountBadFrame(BadFrameReason::kTooLarge);
  stats_.CountError(protocol::ErrorCode::kBadRegion);
  stats_.region_latency.Observe(0.2);
  view_.cache.generated = 9;
  view_.cache.hits = 4;
  view_.open_connections = 3;
  view_.draining = true;
  const Parsed p = Parse(RenderMetrics(view_));
  EXPECT_EQ(p.samples.at("cave_requests_total{kind=\"ping\"}"), "2");
  EXPECT_EQ(p.samples.at("cave_requests_total{kind=\"hello\"}"), "0");
  EXPECT_EQ(p.samples.at("cave_chunks_sent_total"), "1");
  EXPECT_EQ(p.samples.at("cave_chunk_sent_bytes_total{encoding=\"raw\"}"), "1000");
  EXPECT_EQ(p.samples.at("cave_bad_frames_total{reason=\"too_large\"}"), "1");
  EXPECT_EQ(p.samples.at("cave_errors_total{code=\"bad_region\"}"), "1");
  EXPECT_EQ(p.samples.at("cave_chunks_generated_total"), "9");
  EXPECT_EQ(p.samples.at("cave_cache_misses_total"), "9");
  EXPECT_EQ(p.samples.at("cave_cache_hits_total"), "4");
  EXPECT_EQ(p.samples.at("cave_connections_open"), "3");
  EXPECT_EQ(p.samples.at("cave_draining"), "1");
  EXPECT_EQ(p.samples.at("cave_region_latency_seconds_count"), "1");
  EXPECT_EQ(p.samples.at("cave_region_latency_seconds_bucket{le=\"0.1\"}"), "0");
  EXPECT_EQ(p.samples.at("cave_region_latency_seconds_bucket{le=\"0.25\"}"), "1");
  EXPECT_EQ(p.samples.at("cave_build_info{version=\"" CAVE_VERSION
                         "\",generator_version=\"7\",protocol_version=\"1\",world=\"test "
                         "\\\"world\\\"\",seed=\"42\"}"),
            "1");
}

TEST_F(MetricsTest, GenerationPhasesAddUpToTheTotal) {
  ChunkStats c;
  c.wall.classify = 0.01;
  c.wall.cleanup = 0.002;
  c.wall.octree = 0.003;
  c.wall.mesh = 0.004;
  c.wall.smooth = 0.005;
  c.wall.encode = 0.006;
  c.triangles = 100;
  stats_.ObserveGeneration(c, 0.0002, 2400);
  double sum = 0;
  for (const auto& h : stats_.generation) sum += h->Snapshot().sum;
  EXPECT_NEAR(sum, c.wall.Total(), 1e-12);
  // "other" is the canonical encoding and its hash.
  EXPECT_NEAR(stats_.generation[static_cast<size_t>(GenerationPhase::kOther)]->Snapshot().sum,
              0.006, 1e-12);
  EXPECT_EQ(stats_.bytes_per_triangle.Snapshot().sum, 24.0);
  EXPECT_EQ(stats_.encode_seconds.Snapshot().count, 1u);
  // A chunk without triangles has no bytes per triangle.
  stats_.ObserveGeneration(ChunkStats{}, 0.0001, 32);
  EXPECT_EQ(stats_.bytes_per_triangle.Snapshot().count, 1u);
}

}  // namespace
}  // namespace cave
