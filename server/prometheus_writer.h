// Writes the Prometheus text exposition format, version 0.0.4 (what `GET /metrics`
// answers; the format is specified in Prometheus's "Exposition formats" document and
// checked by `promtool check metrics`).
//
//   # HELP cave_requests_total Client messages received, by kind.
//   # TYPE cave_requests_total counter
//   cave_requests_total{kind="hello"} 3
//
// A family is started with Family (its HELP and TYPE lines) and its samples follow at
// once, so that every family's samples are contiguous as the format requires. Label
// values and HELP text are escaped (backslash, double quote in label values, line
// feed); values print as integers when given as integers and otherwise in the shortest
// form that reads back to the same double, with +Inf, -Inf and NaN spelled as the
// format wants. Metric and label names are the server's own constants: they must match
// [a-zA-Z_:][a-zA-Z0-9_:]* and [a-zA-Z_][a-zA-Z0-9_]* (asserted).
//
// Thread safety: one object per thread; plain C++ with no dependencies.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "server/histogram.h"

namespace cave {

enum class MetricType { kCounter, kGauge, kHistogram };

class PrometheusWriter {
 public:
  using Label = std::pair<std::string_view, std::string_view>;
  using Labels = std::initializer_list<Label>;

  // Writes the HELP and TYPE lines of family `name`; the samples written next belong to
  // it. A counter's name should end in _total (the format does not require it, our
  // conventions and promtool's lint do).
  void Family(std::string_view name, MetricType type, std::string_view help);

  // One sample of the current family: `name` + `suffix`, the labels, the value.
  void Sample(Labels labels, uint64_t value) { WriteSample("", labels, Integer(value)); }
  void Sample(Labels labels, double value) { WriteSample("", labels, Double(value)); }

  // The _bucket samples (cumulative, one per bound and le="+Inf"), _sum and _count of a
  // histogram family, each with `labels` plus le for the buckets.
  void HistogramSamples(Labels labels, const HistogramSnapshot& h);

  // The text written so far (every line ends in a line feed).
  const std::string& text() const { return out_; }

  // Value formatting, exposed for tests: "3", "0.25", "0.0001", "1e-05", "+Inf", "-Inf",
  // "NaN".
  static std::string Integer(uint64_t value);
  static std::string Double(double value);
  // Label value escaping: \ -> \\, " -> \", line feed -> \n.
  static std::string EscapeLabelValue(std::string_view value);

 private:
  void WriteSample(std::string_view suffix, Labels labels, const std::string& value,
                   const Label* extra = nullptr);

  std::string out_;
  std::string family_;
};

}  // namespace cave
