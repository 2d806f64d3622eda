#include "client/move_pattern.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

namespace cave {
namespace {

// Per step the walk turns by up to +-kTurn radians and changes its climb by up to
// +-kClimbChange (a fraction of the speed, capped at kMaxClimb): wandering but mostly
// level, as cave passages are.
constexpr double kTurn = 0.6, kClimbChange = 0.2, kMaxClimb = 0.3;

// Uniform in [-1, 1).
double Signed(Prng* prng) {
  return prng->Uniform01() * 2.0 - 1.0;
}

}  // namespace

std::optional<MovePatternKind> ParseMovePattern(const std::string& name) {
  if (name == "walk") return MovePatternKind::kWalk;
  if (name == "random") return MovePatternKind::kRandom;
  if (name == "hotspot") return MovePatternKind::kHotspot;
  return std::nullopt;
}

const char* MovePatternName(MovePatternKind kind) {
  switch (kind) {
    case MovePatternKind::kWalk:
      return "walk";
    case MovePatternKind::kRandom:
      return "random";
    case MovePatternKind::kHotspot:
      return "hotspot";
  }
  return "walk";
}

MovePattern::MovePattern(MovePatternKind kind, uint64_t seed, const glm::dvec3& spawn,
                         const glm::dvec3& bounds_min, const glm::dvec3& bounds_max)
    : kind_(kind), prng_(seed), lo_(bounds_min), hi_(bounds_max) {
  assert(bounds_min.x <= bounds_max.x && bounds_min.y <= bounds_max.y &&
         bounds_min.z <= bounds_max.z);
  spawn_ = position_ = Clamp(spawn);
  heading_ = prng_.Uniform01() * 2.0 * std::numbers::pi;
}

glm::dvec3 MovePattern::Clamp(const glm::dvec3& p) const {
  return glm::clamp(p, lo_, hi_);
}

glm::dvec3 MovePattern::Step(double seconds) {
  switch (kind_) {
    case MovePatternKind::kWalk: {
      heading_ += kTurn * Signed(&prng_);
      climb_ = std::clamp(climb_ + kClimbChange * Signed(&prng_), -kMaxClimb, kMaxClimb);
      const double d = kWalkSpeed * seconds;
      glm::dvec3 next = position_ + d * glm::dvec3(std::cos(heading_), climb_, std::sin(heading_));
      // Bounce: mirror the heading (or climb) on an axis that left the bounds.
      if (next.x < lo_.x || next.x > hi_.x) heading_ = std::numbers::pi - heading_;
      if (next.z < lo_.z || next.z > hi_.z) heading_ = -heading_;
      if (next.y < lo_.y || next.y > hi_.y) climb_ = -climb_;
      position_ = Clamp(next);
      break;
    }
    case MovePatternKind::kRandom:
      position_ =
          Clamp(spawn_ + glm::dvec3(kRandomReach * Signed(&prng_), kRandomReachY * Signed(&prng_),
                                    kRandomReach * Signed(&prng_)));
      break;
    case MovePatternKind::kHotspot:
      position_ = Clamp(spawn_ +
                        kHotspotReach * glm::dvec3(Signed(&prng_), Signed(&prng_), Signed(&prng_)));
      break;
  }
  return position_;
}

}  // namespace cave
