#include "client/replay_manifest.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace cave {
namespace {

namespace p = protocol;
using json = nlohmann::ordered_json;

constexpr const char* kFormat = "cave-replay-manifest";
constexpr int kVersion = 1;

std::string Hex(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

json Vec(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}

// "x,y,z", and "x,y,z@level" above level 0 (as generate's and fetch's --stats name them).
std::string KeyName(const ChunkKey& k) {
  return std::to_string(k.x) + "," + std::to_string(k.y) + "," + std::to_string(k.z) +
         (k.level != 0 ? "@" + std::to_string(k.level) : "");
}

// Parsing helpers: each throws std::runtime_error with a path-like message, caught once.
[[noreturn]] void Bad(const std::string& what) {
  throw std::runtime_error(what);
}

const json& At(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) Bad(where + ": missing \"" + key + "\"");
  return j.at(key);
}

glm::dvec3 ReadVec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    Bad(where + ": expected [x, y, z]");
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

template <typename T>
T ReadNumber(const json& j, const std::string& where) {
  if (!j.is_number()) Bad(where + ": expected a number");
  return j.get<T>();
}

ChunkKey ReadKey(const std::string& name, const std::string& where) {
  ChunkKey k;
  int32_t* out[3] = {&k.x, &k.y, &k.z};
  const char* pos = name.data();
  const char* end = name.data() + name.size();
  const char* at = std::find(pos, end, '@');
  for (int a = 0; a < 3; ++a) {
    const auto [ptr, ec] = std::from_chars(pos, at, *out[a]);
    if (ec != std::errc() || (a < 2 ? ptr == at || *ptr != ',' : ptr != at)) {
      Bad(where + ": bad chunk key \"" + name + "\" (expected \"x,y,z\" or \"x,y,z@level\")");
    }
    pos = ptr + 1;
  }
  if (at != end) {
    const auto [ptr, ec] = std::from_chars(at + 1, end, k.level);
    if (ec != std::errc() || ptr != end || k.level < 1 || k.level > kMaxLevel) {
      Bad(where + ": bad chunk level in \"" + name + "\" (1.." + std::to_string(kMaxLevel) + ")");
    }
  }
  return k;
}

uint64_t ReadHash(const json& j, const std::string& where) {
  const std::string text = j.is_string() ? j.get<std::string>() : "";
  uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (text.size() != 16 || ec != std::errc() || ptr != text.data() + text.size()) {
    Bad(where + ": expected a hash of 16 hex digits");
  }
  return v;
}

}  // namespace

std::string ManifestToJson(const ReplayManifest& m) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  const p::WorldInfo& w = m.world;
  j["world"] = {{"name", w.world_name},
                {"seed", w.seed},
                {"generator_version", w.generator_version},
                {"voxel_size", w.voxel_size},
                {"chunk_size", w.chunk_size},
                {"bounds_min", Vec(w.bounds_min)},
                {"bounds_max", Vec(w.bounds_max)},
                {"spawn", Vec(w.spawn)}};
  j["recorded_with"] = {{"pattern", m.pattern}, {"seed", m.pattern_seed}, {"radius_m", m.radius}};
  if (m.lod) j["recorded_with"]["lod"] = *m.lod;
  json requests = json::array();
  for (const ReplayManifest::Request& r : m.requests) {
    json region;
    if (r.region.kind == p::RegionRequest::Kind::kSphere) {
      region = {{"kind", "sphere"}, {"centre", Vec(r.region.centre)}, {"radius", r.region.radius}};
    } else {
      region = {{"kind", "box"}, {"min", Vec(r.region.box_min)}, {"max", Vec(r.region.box_max)}};
    }
    json entry = {{"region", region}};
    if (r.region.focus) entry["focus"] = Vec(*r.region.focus);
    if (r.region.lod) entry["lod"] = *r.region.lod;
    json chunks = json::object();
    for (const auto& [key, hash] : r.chunks) chunks[KeyName(key)] = Hex(hash);
    entry["chunks"] = chunks;
    requests.push_back(entry);
  }
  j["requests"] = requests;
  return j.dump(1) + "\n";
}

Expected<ReplayManifest> ManifestFromJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Unexpected("not JSON");
  try {
    if (At(j, "format", "manifest") != kFormat) Bad("not a cave-replay-manifest");
    if (At(j, "version", "manifest") != kVersion) Bad("unknown manifest version");
    ReplayManifest m;
    const json& w = At(j, "world", "manifest");
    m.world.world_name = At(w, "name", "world").get<std::string>();
    m.world.seed = ReadNumber<uint64_t>(At(w, "seed", "world"), "world.seed");
    m.world.generator_version =
        ReadNumber<uint32_t>(At(w, "generator_version", "world"), "world.generator_version");
    m.world.voxel_size = ReadNumber<double>(At(w, "voxel_size", "world"), "world.voxel_size");
    m.world.chunk_size = ReadNumber<uint32_t>(At(w, "chunk_size", "world"), "world.chunk_size");
    m.world.bounds_min = ReadVec(At(w, "bounds_min", "world"), "world.bounds_min");
    m.world.bounds_max = ReadVec(At(w, "bounds_max", "world"), "world.bounds_max");
    m.world.spawn = ReadVec(At(w, "spawn", "world"), "world.spawn");
    if (j.contains("recorded_with")) {
      const json& r = j["recorded_with"];
      m.pattern = r.value("pattern", "");
      m.pattern_seed = r.value("seed", uint64_t{0});
      m.radius = r.value("radius_m", 0.0);
      if (r.contains("lod") && r["lod"].is_array()) {
        std::vector<double> starts;
        for (const json& d : r["lod"]) starts.push_back(ReadNumber<double>(d, "recorded_with.lod"));
        m.lod = std::move(starts);
      }
    }
    const json& requests = At(j, "requests", "manifest");
    if (!requests.is_array()) Bad("requests: expected an array");
    if (requests.size() > kMaxManifestRequests) Bad("more than 100000 requests");
    for (size_t i = 0; i < requests.size(); ++i) {
      const std::string where = "requests[" + std::to_string(i) + "]";
      const json& r = requests[i];
      ReplayManifest::Request out;
      const json& region = At(r, "region", where);
      const std::string kind = At(region, "kind", where + ".region").get<std::string>();
      if (kind == "sphere") {
        out.region.kind = p::RegionRequest::Kind::kSphere;
        out.region.centre = ReadVec(At(region, "centre", where), where + ".region.centre");
        out.region.radius = ReadNumber<double>(At(region, "radius", where), where + ".radius");
      } else if (kind == "box") {
        out.region.kind = p::RegionRequest::Kind::kBox;
        out.region.box_min = ReadVec(At(region, "min", where), where + ".region.min");
        out.region.box_max = ReadVec(At(region, "max", where), where + ".region.max");
      } else {
        Bad(where + ".region.kind: expected \"sphere\" or \"box\"");
      }
      if (r.contains("focus")) out.region.focus = ReadVec(r["focus"], where + ".focus");
      if (r.contains("lod")) {
        const json& lod = r["lod"];
        if (!lod.is_array() || lod.size() > kMaxLevel)
          Bad(where + ".lod: expected up to 8 numbers");
        std::vector<double> starts;
        for (size_t k = 0; k < lod.size(); ++k)
          starts.push_back(ReadNumber<double>(lod[k], where + ".lod[" + std::to_string(k) + "]"));
        out.region.lod = std::move(starts);
      }
      const json& chunks = At(r, "chunks", where);
      if (!chunks.is_object()) Bad(where + ".chunks: expected an object");
      for (const auto& [name, hash] : chunks.items()) {
        const std::string at = where + ".chunks[\"" + name + "\"]";
        out.chunks[ReadKey(name, at)] = ReadHash(hash, at);
      }
      m.requests.push_back(std::move(out));
    }
    return m;
  } catch (const std::exception& e) {  // Bad() and nlohmann's type errors
    return Unexpected(e.what());
  }
}

Status CompareWorld(const p::WorldInfo& expected, const p::WorldInfo& actual) {
  auto differs = [](const std::string& what, const auto& e, const auto& a) {
    return what + ": the server has " + std::to_string(a) + ", the manifest " + std::to_string(e);
  };
  if (actual.generator_version != expected.generator_version) {
    return Unexpected(
        differs("generator version", expected.generator_version, actual.generator_version));
  }
  if (actual.seed != expected.seed)
    return Unexpected(differs("world seed", expected.seed, actual.seed));
  if (actual.voxel_size != expected.voxel_size) {
    return Unexpected(differs("voxel size", expected.voxel_size, actual.voxel_size));
  }
  if (actual.chunk_size != expected.chunk_size) {
    return Unexpected(differs("chunk size", expected.chunk_size, actual.chunk_size));
  }
  return OkStatus();
}

Status CompareChunks(const std::map<ChunkKey, uint64_t>& expected,
                     const std::map<ChunkKey, uint64_t>& actual) {
  auto e = expected.begin();
  auto a = actual.begin();
  while (e != expected.end() || a != actual.end()) {
    if (a == actual.end() || (e != expected.end() && e->first < a->first)) {
      return Unexpected("chunk " + e->first.ToString() + ": missing (the manifest has " +
                        Hex(e->second) + ")");
    }
    if (e == expected.end() || a->first < e->first) {
      return Unexpected("chunk " + a->first.ToString() + ": received but not in the manifest");
    }
    if (e->second != a->second) {
      return Unexpected("chunk " + e->first.ToString() + ": hash " + Hex(a->second) +
                        ", the manifest says " + Hex(e->second));
    }
    ++e;
    ++a;
  }
  return OkStatus();
}

}  // namespace cave
