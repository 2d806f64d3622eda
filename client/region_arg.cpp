#include "client/region_arg.h"

#include <cmath>
#include <cstdlib>

#include <glm/common.hpp>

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

glm::dvec3 InsideOf(const p::RegionRequest& request) {
  if (request.focus) return *request.focus;
  if (request.kind == p::RegionRequest::Kind::kSphere) return request.centre;
  return 0.5 * (request.box_min + request.box_max);
}

}  // namespace cave
