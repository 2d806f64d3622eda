// Small worlds for the chunk tests.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "common/world/world.h"

namespace cave::testing {

// Two chambers joined by a winding tunnel, with stalactites, across a few chunks of 16.
inline WorldSpec TwoChamberSpec(uint64_t seed = 5) {
  WorldSpec s;
  s.name = "two chambers";
  s.seed = seed;
  s.voxel_size = 0.5;
  s.chunk_size = 16;
  s.noise = WorldNoise{NoiseKind::kPerlin, seed, 0.15, 3};
  s.bias = 0.3;
  s.cleanup_extent = 6;
  s.smooth_iterations = 2;
  SpeleothemParams sp;
  sp.families = {{6, 2.0, 4.0, 1.5}, {10, 1.5, 2.5, 4.0}};
  sp.ratio = 1.5;
  s.speleothems = sp;
  s.primitives.push_back({Sphere{glm::dvec3(6.0, 6.0, 6.0), 6.0}, 0.4, true, 11});
  s.primitives.push_back(
      {Ellipsoid{glm::dvec3(19.0, 5.0, 10.0), glm::dvec3(5.0, 4.0, 6.0)}, 0.4, true, 12});
  s.primitives.push_back(
      {Capsule{glm::dvec3(6.0, 6.0, 6.0), glm::dvec3(12.0, 4.0, 9.0), 2.0}, 0.3, false, 0});
  s.primitives.push_back(
      {Capsule{glm::dvec3(12.0, 4.0, 9.0), glm::dvec3(19.0, 5.0, 10.0), 2.0}, 0.3, false, 0});
  return s;
}

// The thesis's single sphere (core 0) in a world of 1 m voxels: equivalent to
// cave-client model --depth D when the noise frequency is scaled by 1/N (the thesis's
// pure Laplacian smoothing: no surface projection).
inline WorldSpec ThesisSphereSpec(int n, double model_frequency, int octaves, uint64_t seed,
                                  int cleanup_extent, int smooth_iterations, int chunk_size) {
  WorldSpec s;
  s.name = "thesis sphere";
  s.seed = seed;
  s.voxel_size = 1.0;
  s.chunk_size = chunk_size;
  s.noise = WorldNoise{NoiseKind::kPerlin, seed, model_frequency / n, octaves};
  s.bias = 0.05;
  s.cleanup_extent = cleanup_extent;
  s.smooth_iterations = smooth_iterations;
  s.lambda = 0.5;
  s.surface_projection = false;
  s.primitives.push_back({Sphere{glm::dvec3(0.5 * n), 0.5 * n}, 0.0, false, 0});
  return s;
}

inline World MustBuild(const WorldSpec& spec) {
  Expected<World> w = World::Build(spec);
  if (!w) ADD_FAILURE() << "World::Build: " << w.error();
  return std::move(*w);
}

}  // namespace cave::testing
