#include "server/prometheus_writer.h"

#include <cassert>
#include <charconv>
#include <cmath>

namespace cave {
namespace {

bool NameChar(char c, bool first, bool colon) {
  const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  const bool digit = c >= '0' && c <= '9';
  return letter || (colon && c == ':') || (!first && digit);
}

[[maybe_unused]] bool ValidName(std::string_view name, bool colon) {
  if (name.empty()) return false;
  for (size_t i = 0; i < name.size(); ++i) {
    if (!NameChar(name[i], i == 0, colon)) return false;
  }
  // Names starting with __ are reserved for Prometheus's internal use.
  return name.substr(0, 2) != "__";
}

const char* TypeName(MetricType type) {
  switch (type) {
    case MetricType::kCounter:
      return "counter";
    case MetricType::kGauge:
      return "gauge";
    case MetricType::kHistogram:
      return "histogram";
  }
  return "untyped";
}

// HELP text: only backslash and line feed are escaped.
std::string EscapeHelp(std::string_view help) {
  std::string out;
  for (char c : help) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::string PrometheusWriter::Integer(uint64_t value) {
  return std::to_string(value);
}

std::string PrometheusWriter::Double(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  char buffer[32];
  // The shortest representation that parses back to the same double, in %g style
  // ("0.0001", "1e-05", "2.5"), as Prometheus's own Go client writes its bounds
  // (strconv 'g', -1); Go's ParseFloat reads every form.
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general);
  assert(result.ec == std::errc());
  return std::string(buffer, result.ptr);
}

std::string PrometheusWriter::EscapeLabelValue(std::string_view value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

void PrometheusWriter::Family(std::string_view name, MetricType type, std::string_view help) {
  assert(ValidName(name, /*colon=*/true));
  family_ = std::string(name);
  out_ += "# HELP " + family_ + " " + EscapeHelp(help) + "\n";
  out_ += "# TYPE " + family_ + " " + TypeName(type) + "\n";
}

void PrometheusWriter::WriteSample(std::string_view suffix, Labels labels, const std::string& value,
                                   const Label* extra) {
  assert(!family_.empty());
  out_ += family_;
  out_ += suffix;
  if (labels.size() > 0 || extra) {
    out_ += '{';
    bool first = true;
    auto add = [&](const Label& l) {
      assert(ValidName(l.first, /*colon=*/false));
      if (!first) out_ += ',';
      first = false;
      out_ += l.first;
      out_ += "=\"";
      out_ += EscapeLabelValue(l.second);
      out_ += '"';
    };
    for (const Label& l : labels) add(l);
    if (extra) add(*extra);
    out_ += '}';
  }
  out_ += ' ';
  out_ += value;
  out_ += '\n';
}

void PrometheusWriter::HistogramSamples(Labels labels, const HistogramSnapshot& h) {
  assert(h.counts.size() == h.bounds.size() + 1);
  uint64_t cumulative = 0;
  for (size_t i = 0; i <= h.bounds.size(); ++i) {
    cumulative += h.counts[i];
    const std::string le = i < h.bounds.size() ? Double(h.bounds[i]) : "+Inf";
    const Label extra{"le", le};
    WriteSample("_bucket", labels, Integer(cumulative), &extra);
  }
  WriteSample("_sum", labels, Double(h.sum));
  WriteSample("_count", labels, Integer(cumulative));
}

}  // namespace cave
