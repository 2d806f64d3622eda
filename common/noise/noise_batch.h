// Batch evaluation of FractalNoise: N points in, N values out, with SIMD (Highway,
// dynamic dispatch: the best instruction set of the running CPU, chosen at the first
// call), bit-identical to FractalNoise::Sample on every point and every target.
//
// How it stays bit-identical (DESIGN.md, Determinism): each lane performs the scalar
// code's IEEE double operations in the scalar code's order (the build has
// -ffp-contract=off, and the kernel never uses a fused multiply-add), with no
// approximations; floor is an exact rounding instruction (or Highway's exact emulation)
// where the scalar code truncates to int64 and corrects, which gives the same integer;
// the permutation and gradient lookups are gathers from tables built from the same
// LatticeHash and kEdgeGradients; clamps return std::clamp's bits (min/max only where
// no bound is zero: they treat zeros of both signs differently). The test
// (tests/common/noise/noise_batch_test.cpp) compares all bits over millions of points for
// every target the machine running it supports.
//
// Lanes: 8 doubles per vector with AVX-512 (Highway's AVX3 targets), 4 with AVX2, 2 with
// SSE4/SSSE3, 1 with the portable fallback (Highway's SCALAR target with Debian 12's
// GCC 12.2, for which Highway disables EMU128 because of a GCC bug; EMU128 with GCC >=
// 12.3). Setting the environment variable CAVE_NOISE_SCALAR=1 before the first call
// restricts dispatch to that fallback (plain C++), to run any test suite on the scalar
// target (ctest NoiseBatchScalarTarget).
//
// Thread safety: a NoiseBatch is immutable after construction; Sample() may be called
// from any number of threads at once. It owns copies of everything it needs (it does
// not keep a reference to the FractalNoise it was built from).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/noise/fractal_noise.h"

namespace cave {

// The tables a kernel reads, in the layout the vector gathers want. Exposed only so the
// per-target kernels in noise_batch.cpp can take it by reference; not an API.
struct NoiseBatchTables {
  NoiseKind kind = NoiseKind::kPerlin;
  int octaves = 0;
  double amplitude_sum = 0.0;
  // Per octave: multiplier (frequency * 2^i), amplitude (2^-i) and lattice shift, the
  // values FractalNoise's octave loop arrives at.
  double frequency[FractalNoise::kMaxOctaves] = {};
  double amplitude[FractalNoise::kMaxOctaves] = {};
  double offset_x[FractalNoise::kMaxOctaves] = {};
  double offset_y[FractalNoise::kMaxOctaves] = {};
  double offset_z[FractalNoise::kMaxOctaves] = {};
  // perm[i] (i < 512) and perm[i] | perm[i + 1] << 32 (one gather for two neighbours;
  // perm[512] is taken as perm[0], which is never read).
  alignas(64) int64_t perm[2 * LatticeHash::kSize] = {};
  alignas(64) int64_t perm_pair[2 * LatticeHash::kSize] = {};
  // The gradient of hash perm[i] (kEdgeGradients[perm[i] & 15] for Perlin,
  // [perm[i] % 12] for simplex) as three 12-bit fields holding the top 12 bits (sign and
  // exponent) of the doubles -1.0, 0.0 or +1.0: x in bits 52..63, y in 40..51, z in
  // 28..39, so a shift and a mask rebuild each component exactly.
  alignas(64) int64_t gradient[2 * LatticeHash::kSize] = {};
};

class NoiseBatch {
 public:
  // Copies the octave constants and the permutation of `noise` (which may be destroyed
  // afterwards). About 13 KiB (three 512-entry tables, built by one loop over them).
  explicit NoiseBatch(const FractalNoise& noise);

  // out[i] = noise.Sample({x[i], y[i], z[i]}) bit for bit, for i in [0, n).
  // - Sizes: any n (0 does nothing); the points that do not fill a whole vector are
  //   evaluated through a padded copy, bit-identical too. For throughput pass hundreds of
  //   points per call (a 32-voxel row is fine): each call has a fixed cost (the
  //   dispatch, the tail).
  // - Alignment: none required (unaligned loads and stores).
  // - Aliasing: out may be the same array as x, y or z; otherwise the arrays must not
  //   overlap.
  // - Range (checked with assertions in debug builds): every coordinate finite and
  //   |c| * frequency * 2^(octaves - 1) + 256 < 2^50, the range in which the vector
  //   floor-and-wrap of the lattice cell is exact (the world's coordinates stay below
  //   1.1e6 m, frequency <= 1000 and octaves <= 16, i.e. below 2^46). FractalNoise's own
  //   precondition is 2^60; between 2^50 and 2^60 the two may differ.
  // No allocation, no locks (after the first call, which picks the target).
  void Sample(const double* x, const double* y, const double* z, size_t n, double* out) const;

  const NoiseParams& params() const { return params_; }

 private:
  NoiseParams params_;
  NoiseBatchTables tables_;
};

// Name of the Highway target ("AVX3", "AVX2", "SSE4", "SSSE3", "SCALAR", ...) that
// Sample() runs on now: the best one compiled into noise_batch.cpp that this CPU supports
// and that is not disabled (CAVE_NOISE_SCALAR, ForceNoiseBatchTargetForTest). For logs
// and benchmark labels. Thread-safe.
std::string NoiseBatchTargetName();

// The names of every target Sample() may run on in this process, best first: compiled
// in, supported by this CPU, allowed by CAVE_NOISE_SCALAR. Thread-safe, but it makes
// Highway redo its choice of target: a Sample() running at the same time may run on any
// compiled target (with the same bits, but CAVE_NOISE_SCALAR not yet applied).
std::vector<std::string> NoiseBatchTargets();

// Tests only: makes every following Sample() in the process run on the target `name` (one
// of NoiseBatchTargets()), or restores the normal choice for an empty name. Returns false
// for any other name, with the normal choice restored. Not thread-safe: call it while no
// Sample() runs (it rewrites Highway's process-wide dispatch state).
bool ForceNoiseBatchTargetForTest(const std::string& name);

}  // namespace cave
