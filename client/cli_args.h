// A small command-line flag parser for the client's subcommands: `--name value` and
// boolean `--name` flags, each declared up front, with clear messages for unknown
// flags, missing values and malformed numbers.
//
// Thread safety: none needed (used from main only).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/base/expected.h"
#include "common/chunk/chunk_codec.h"

namespace cave {

class CliArgs {
 public:
  // Declares a flag taking a value (`--name VALUE`) or a switch (`--name`).
  void AddValue(const std::string& name, const std::string& help);
  void AddSwitch(const std::string& name, const std::string& help);

  // Parses argv[first..argc). On failure (an unexpected argument, an unknown flag, a
  // missing value) returns the reason, naming the argument.
  Status Parse(int argc, char** argv, int first);

  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  std::optional<std::string> Value(const std::string& name) const;

  // Typed getters: the flag's value, `fallback` if the flag is absent; if present but
  // malformed (not a whole number / finite number), a reason naming the flag and value
  // ("--threads expects a whole number, got 'x'").
  Expected<int> GetInt(const std::string& name, int fallback) const;
  Expected<double> GetDouble(const std::string& name, double fallback) const;
  Expected<uint64_t> GetUint64(const std::string& name, uint64_t fallback) const;
  // A mesh encoding by name (MeshEncodingName: raw, meshopt).
  Expected<MeshEncoding> GetEncoding(const std::string& name, MeshEncoding fallback) const;

  // "  --name VALUE   help" lines for usage text.
  std::string Help() const;

 private:
  struct Spec {
    bool takes_value;
    std::string help;
  };
  std::vector<std::pair<std::string, Spec>> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
};

}  // namespace cave
