#include "client/cli_args.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace cave {

void CliArgs::AddValue(const std::string& name, const std::string& help) {
  specs_[name] = Spec{true, help};
  order_.emplace_back(name, Spec{true, help});
}

void CliArgs::AddSwitch(const std::string& name, const std::string& help) {
  specs_[name] = Spec{false, help};
  order_.emplace_back(name, Spec{false, help});
}

Status CliArgs::Parse(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) {
      return Unexpected("unexpected argument '" + arg + "'");
    }
    const std::string name = arg.substr(2);
    const auto it = specs_.find(name);
    if (it == specs_.end()) {
      return Unexpected("unknown flag '" + arg + "'");
    }
    if (!it->second.takes_value) {
      values_[name] = "";
      continue;
    }
    if (i + 1 >= argc) {
      return Unexpected("flag '" + arg + "' needs a value");
    }
    values_[name] = argv[++i];
  }
  return OkStatus();
}

std::optional<std::string> CliArgs::Value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

Expected<int> CliArgs::GetInt(const std::string& name, int fallback) const {
  const auto v = Value(name);
  if (!v) return fallback;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), value);
  if (ec != std::errc() || ptr != v->data() + v->size()) {
    return Unexpected("--" + name + " expects a whole number, got '" + *v + "'");
  }
  return value;
}

Expected<uint64_t> CliArgs::GetUint64(const std::string& name, uint64_t fallback) const {
  const auto v = Value(name);
  if (!v) return fallback;
  uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), value);
  if (ec != std::errc() || ptr != v->data() + v->size()) {
    return Unexpected("--" + name + " expects a non-negative whole number, got '" + *v + "'");
  }
  return value;
}

Expected<double> CliArgs::GetDouble(const std::string& name, double fallback) const {
  const auto v = Value(name);
  if (!v) return fallback;
  // strtod accepts "inf"/"nan"; both are rejected below.
  char* end = nullptr;
  const double value = std::strtod(v->c_str(), &end);
  if (v->empty() || end != v->c_str() + v->size() || !std::isfinite(value)) {
    return Unexpected("--" + name + " expects a finite number, got '" + *v + "'");
  }
  return value;
}

std::string CliArgs::Help() const {
  std::string out;
  for (const auto& [name, spec] : order_) {
    std::string left = "  --" + name + (spec.takes_value ? " VALUE" : "");
    if (left.size() < 28) left.resize(28, ' ');
    out += left + " " + spec.help + "\n";
  }
  return out;
}

Expected<MeshEncoding> CliArgs::GetEncoding(const std::string& name, MeshEncoding fallback) const {
  const std::optional<std::string> v = Value(name);
  if (!v) return fallback;
  const std::optional<MeshEncoding> e = MeshEncodingFromName(*v);
  if (!e) {
    return Unexpected("--" + name + " must be raw or meshopt, not '" + *v + "'");
  }
  return *e;
}

}  // namespace cave
