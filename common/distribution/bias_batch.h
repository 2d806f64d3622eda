// The distribution function's test "Bias(t, b) > noise" (thesis 3.1, Fig. 3.2) over
// arrays, with SIMD, bit for bit the scalar decision (bias.h).
//
// Why: after the SIMD noise kernel (noise_batch.h) the scalar libm pow of BiasWith was
// the largest single cost left in the per-voxel and per-point rule (7-9 % of a chunk,
// perf on the dense test world). Only the comparison matters, not the value, so each
// lane first compares an approximation, exp(exponent * log(t)) from Highway's vector
// Log and Exp (documented errors: 4 and 1 ulp), with the noise; a lane whose two sides
// are within a relative 1e-9 of each other (or whose t or approximation is tiny, where
// the relative bound is not argued) is decided by BiasWith itself. The approximation's
// relative error is below |exponent * log(t)| * 5 ulp + 1 ulp, under 1.5e-13 for every
// approximation above 1e-280 (|exponent * log t| < 645), four orders of magnitude inside
// the margin, and BiasWith (glibc pow) is within 1 ulp of the true power: wherever the
// approximation decides, pow decides the same. Only lanes within that 2e-9-wide window
// (relative) around the noise, which is spread over [0, 1], need pow.
//
// Targets: Highway's dynamic dispatch, the process-wide choice that noise_batch.h
// describes (CAVE_NOISE_SCALAR, once the noise kernel has applied it, and
// ForceNoiseBatchTargetForTest govern this kernel too); every target gives the same
// decisions (tested on each).
//
// Thread safety: pure over caller-owned arrays.
#pragma once

#include <cstddef>
#include <cstdint>

namespace cave {

// above[i] = BiasWith(t[i], exponent) > noise[i] ? 1 : 0 for i in [0, n), exactly.
// Domain (checked with assertions in debug builds): t[i] in [0, 1], exponent > 0 and
// finite (BiasExponent of a b in (0, 1)), noise[i] finite. No alignment required; the
// arrays must not overlap `above`. No allocation.
void BiasAboveBatch(const double* t, const double* noise, size_t n, double exponent,
                    uint8_t* above);

}  // namespace cave
