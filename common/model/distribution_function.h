// The distribution function of thesis 3.1 (Fig. 3.2): is a point stone or air?
//
//   t = clamp(foundation distance, 0, 1);  stone iff t >= 1 or bias(t, b) > noise(P).
//
// Everything outside the foundation (t >= 1) is stone, as the thesis's sphere rule
// says ("if the distance PC is larger than R ... stone"); deciding it without sampling
// the noise is what lets later stages skip whole solid regions. Inside, the thesis's
// rule holds unchanged. Noise is sampled at P * noise_scale (the single model passes
// 1/N so that the noise frequency counts periods across the model).
//
// With a speleothem field the function is the "new distribution function" of Fig. 5.4:
// a point the original rule calls air is stone if a stalactite or stalagmite holds it.
//
// Thread safety: immutable after construction; IsStone() may be called concurrently
// as long as each thread passes its own counters (or none).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "common/distribution/shape.h"
#include "common/noise/fractal_noise.h"
#include "common/speleothem/speleothem_field.h"

namespace cave {

// Evaluation counts, for comparison with thesis Tables 3.8 and 3.9.
struct SampleCounters {
  uint64_t calls = 0;  // distribution-function evaluations ("sampling times in space")
  uint64_t noise = 0;  // of which needed a noise sample
};

class DistributionFunction {
 public:
  // Preconditions (asserted): 0 < bias < 1, noise_scale > 0. `speleothems` (may be
  // null) is not owned and must outlive the function; it works in the same coordinates.
  DistributionFunction(Foundation foundation, const NoiseParams& noise, double bias,
                       double noise_scale, const SpeleothemField* speleothems = nullptr);

  bool IsStone(const glm::dvec3& p, SampleCounters* counters = nullptr) const;

  const Foundation& foundation() const { return foundation_; }
  const FractalNoise& noise() const { return noise_; }
  double bias() const { return bias_; }

 private:
  Foundation foundation_;
  FractalNoise noise_;
  double bias_;
  double noise_scale_;
  const SpeleothemField* speleothems_;
};

}  // namespace cave
