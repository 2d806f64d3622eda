// How a simulated game client moves through the world (`cave-client load`, `record`):
// a deterministic sequence of positions from a seed, one per step, always inside the
// world's bounds. Patterns:
//  - walk:    a random walk from spawn at kWalkSpeed m/s; the heading turns a little
//             every step and bounces off the bounds. Neighbouring requests share most
//             chunks, as a player's do.
//  - random:  every step a jump to a random point of a box around spawn (kRandomReach
//             across horizontally, kRandomReachY vertically), clipped to the bounds: a
//             cold, cache-hostile load.
//  - hotspot: every step a random point within kHotspotReach of spawn, so many clients
//             share the same few chunks (a crowd at one place; the cache-friendly load).
// The walk does not follow passages (the client has no density field); the spawn is in
// a chamber, and the region requested around each position is what exercises the server.
//
// Thread safety: a MovePattern is a mutable value; use one per client thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "common/noise/prng.h"

namespace cave {

enum class MovePatternKind { kWalk, kRandom, kHotspot };

// "walk", "random", "hotspot"; std::nullopt for anything else.
std::optional<MovePatternKind> ParseMovePattern(const std::string& name);
const char* MovePatternName(MovePatternKind kind);

// A few metres per second: a walking player.
inline constexpr double kWalkSpeed = 3.0;
// Half-widths (metres) of the boxes around spawn that `random` and `hotspot` draw from.
inline constexpr double kRandomReach = 128.0, kRandomReachY = 32.0, kHotspotReach = 8.0;

class MovePattern {
 public:
  // Starts at `spawn` (clamped into [bounds_min, bounds_max]). `seed` picks the
  // sequence; the load command gives each client HashCombine(seed, client_index).
  // Precondition (asserted): bounds_min <= bounds_max per axis.
  MovePattern(MovePatternKind kind, uint64_t seed, const glm::dvec3& spawn,
              const glm::dvec3& bounds_min, const glm::dvec3& bounds_max);

  // Advances by `seconds` (the walk's distance is kWalkSpeed * seconds; the jumps of
  // `random` and `hotspot` ignore it) and returns the new position, inside the bounds.
  glm::dvec3 Step(double seconds);

  const glm::dvec3& position() const { return position_; }

 private:
  glm::dvec3 Clamp(const glm::dvec3& p) const;

  MovePatternKind kind_;
  Prng prng_;
  glm::dvec3 spawn_, lo_, hi_, position_;
  double heading_ = 0, climb_ = 0;  // walk: radians about +y; vertical speed fraction
};

}  // namespace cave
