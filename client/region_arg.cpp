#include "client/region_arg.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <glm/common.hpp>

#include "common/chunk/lod_cover.h"

namespace cave {
namespace {

namespace p = protocol;

// Reads `count` finite numbers after argv[*i] (a flag) into `out`, advancing *i past them.
Status TakeNumbers(int argc, char** argv, int* i, int count, double* out) {
  const std::string flag = argv[*i];
  if (*i + count >= argc) {
    return Unexpected(flag + " needs " + std::to_string(count) + " numbers");
  }
  for (int k = 0; k < count; ++k) {
    const char* text = argv[*i + 1 + k];
    char* end = nullptr;
    out[k] = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(out[k])) {
      return Unexpected(flag + " expects finite numbers, got '" + text + "'");
    }
  }
  *i += count;
  return OkStatus();
}

}  // namespace

Expected<RegionArgs> SplitRegionArg(int argc, char** argv, int first, bool allow_sphere) {
  RegionArgs out;
  out.rest.push_back(argv[0]);
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool box = arg == "--box";
    if (box || (allow_sphere && arg == "--sphere")) {
      if (out.region) {
        return Unexpected(allow_sphere ? "give one --box or one --sphere" : "give one --box");
      }
      RegionArg r;
      r.kind = box ? p::RegionRequest::Kind::kBox : p::RegionRequest::Kind::kSphere;
      if (Status taken = TakeNumbers(argc, argv, &i, box ? 6 : 4, r.v); !taken) {
        return Unexpected(taken.error());
      }
      if (!box && !(r.v[3] > 0)) return Unexpected("--sphere needs a positive radius");
      out.region = r;
      continue;
    }
    out.rest.push_back(argv[i]);
  }
  return out;
}

p::RegionRequest RequestOf(const RegionArg& region, uint32_t id) {
  p::RegionRequest request;
  request.request_id = id;
  request.kind = region.kind;
  const double* v = region.v;
  if (region.kind == p::RegionRequest::Kind::kBox) {
    request.box_min = glm::min(glm::dvec3(v[0], v[1], v[2]), glm::dvec3(v[3], v[4], v[5]));
    request.box_max = glm::max(glm::dvec3(v[0], v[1], v[2]), glm::dvec3(v[3], v[4], v[5]));
  } else {
    request.centre = {v[0], v[1], v[2]};
    request.radius = v[3];
  }
  return request;
}

namespace {

// "1,2.5,40" as numbers; fails naming `flag` if an entry is empty, not a number or not
// finite.
Expected<std::vector<double>> ParseNumberList(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  size_t begin = 0;
  for (;;) {
    const size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    char* stop = nullptr;
    const double v = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() || !std::isfinite(v)) {
      return Unexpected(flag + " takes comma-separated finite numbers, got '" + text + "'");
    }
    out.push_back(v);
    if (end == text.size()) return out;
    begin = end + 1;
  }
}

}  // namespace

void AddLodPolicyFlag(CliArgs* args) {
  args->AddValue("lod",
                 "D1,D2,...: a level-of-detail cover; level i may begin Di metres from the focus");
}

Expected<std::optional<std::vector<double>>> ReadLodPolicyFlag(const CliArgs& args) {
  const auto lod = args.Value("lod");
  if (!lod) return std::optional<std::vector<double>>();
  Expected<std::vector<double>> starts = ParseNumberList(*lod, "--lod");
  if (!starts) return Unexpected(starts.error());
  // The shared rule's check (lod_cover.h), here so that a bad list is a usage error.
  if (Status valid = CheckLodPolicy(LodPolicy{glm::dvec3(0.0), *starts}); !valid)
    return Unexpected("--lod: " + valid.error());
  return std::optional<std::vector<double>>(*std::move(starts));
}

void AddLodFlags(CliArgs* args) {
  AddLodPolicyFlag(args);
  args->AddValue("focus",
                 "X,Y,Z: the point the chunks are nearest-first to and the levels "
                 "are measured from (default: the region's centre)");
}

Status ReadLodFlags(const CliArgs& args, p::RegionRequest* request) {
  Expected<std::optional<std::vector<double>>> lod = ReadLodPolicyFlag(args);
  if (!lod) return Unexpected(lod.error());
  if (*lod) request->lod = **lod;
  if (const auto focus = args.Value("focus")) {
    Expected<std::vector<double>> xyz = ParseNumberList(*focus, "--focus");
    if (!xyz) return Unexpected(xyz.error());
    if (xyz->size() != 3) return Unexpected("--focus takes X,Y,Z");
    request->focus = glm::dvec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
  }
  return OkStatus();
}

glm::dvec3 InsideOf(const p::RegionRequest& request) {
  if (request.focus) return *request.focus;
  if (request.kind == p::RegionRequest::Kind::kSphere) return request.centre;
  return 0.5 * (request.box_min + request.box_max);
}

}  // namespace cave
