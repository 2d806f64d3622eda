#include "server/prometheus_writer.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace cave {
namespace {

TEST(PrometheusWriter, FamilyThenSamples) {
  PrometheusWriter w;
  w.Family("cave_things_total", MetricType::kCounter, "Things seen.");
  w.Sample({}, uint64_t{3});
  w.Family("cave_level", MetricType::kGauge, "A level.");
  w.Sample({{"kind", "a"}, {"side", "b"}}, 0.5);
  EXPECT_EQ(w.text(),
            "# HELP cave_things_total Things seen.\n"
            "# TYPE cave_things_total counter\n"
            "cave_things_total 3\n"
            "# HELP cave_level A level.\n"
            "# TYPE cave_level gauge\n"
            "cave_level{kind=\"a\",side=\"b\"} 0.5\n");
}

TEST(PrometheusWriter, EscapesLabelValuesAndHelp) {
  EXPECT_EQ(PrometheusWriter::EscapeLabelValue("a\\b\"c\nd"), "a\\\\b\\\"c\\nd");
  PrometheusWriter w;
  w.Family("cave_x", MetricType::kGauge, "line one\nback\\slash \"quotes stay\"");
  w.Sample({{"world", "my \"cave\"\n"}}, uint64_t{1});
  EXPECT_EQ(w.text(),
            "# HELP cave_x line one\\nback\\\\slash \"quotes stay\"\n"
            "# TYPE cave_x gauge\n"
            "cave_x{world=\"my \\\"cave\\\"\\n\"} 1\n");
}

TEST(PrometheusWriter, FormatsValuesAsTheFormatWants) {
  EXPECT_EQ(PrometheusWriter::Integer(18446744073709551615ull), "18446744073709551615");
  EXPECT_EQ(PrometheusWriter::Double(0.25), "0.25");
  EXPECT_EQ(PrometheusWriter::Double(0.0001), "0.0001");
  EXPECT_EQ(PrometheusWriter::Double(1e-05), "1e-05");
  EXPECT_EQ(PrometheusWriter::Double(120), "120");
  EXPECT_EQ(PrometheusWriter::Double(0.1 + 0.2), "0.30000000000000004");  // round-trips
  EXPECT_EQ(PrometheusWriter::Double(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(PrometheusWriter::Double(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(PrometheusWriter::Double(std::nan("")), "NaN");
}

TEST(PrometheusWriter, HistogramBucketsAreCumulativeWithInfSumAndCount) {
  Histogram h({0.1, 1});
  for (double v : {0.05, 0.5, 0.7, 3.0}) h.Observe(v);
  PrometheusWriter w;
  w.Family("cave_latency_seconds", MetricType::kHistogram, "Latency.");
  w.HistogramSamples({{"phase", "mesh"}}, h.Snapshot());
  EXPECT_EQ(w.text(),
            "# HELP cave_latency_seconds Latency.\n"
            "# TYPE cave_latency_seconds histogram\n"
            "cave_latency_seconds_bucket{phase=\"mesh\",le=\"0.1\"} 1\n"
            "cave_latency_seconds_bucket{phase=\"mesh\",le=\"1\"} 3\n"
            "cave_latency_seconds_bucket{phase=\"mesh\",le=\"+Inf\"} 4\n"
            "cave_latency_seconds_sum{phase=\"mesh\"} 4.25\n"
            "cave_latency_seconds_count{phase=\"mesh\"} 4\n");
}

TEST(PrometheusWriter, EmptyHistogramStillHasEveryBucket) {
  Histogram h({1});
  PrometheusWriter w;
  w.Family("cave_h", MetricType::kHistogram, "H.");
  w.HistogramSamples({}, h.Snapshot());
  EXPECT_EQ(w.text(),
            "# HELP cave_h H.\n# TYPE cave_h histogram\n"
            "cave_h_bucket{le=\"1\"} 0\ncave_h_bucket{le=\"+Inf\"} 0\n"
            "cave_h_sum 0\ncave_h_count 0\n");
}

}  // namespace
}  // namespace cave
