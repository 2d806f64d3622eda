// Perlin's bias and gain curves (thesis 2.7.4, Figs. 2.8 and 2.9), used by the
// distribution function (thesis 3.1, Fig. 3.2: stone iff Bias(t, b) > noise(P)).
//
// Both are pure functions of their arguments; call them from any thread. They use libm
// pow and log, so they are bit-exact for a given build and C library (DESIGN.md,
// Determinism: same build, x86-64).
#pragma once

namespace cave {

// Bias(t, b) = t^(log(b) / log(0.5)) (Fig. 2.8): bends [0, 1] onto itself so that
// 0.5 maps to b. Bias(0, b) == 0, Bias(1, b) == 1, Bias(0.5, b) == b up to rounding
// (a few ulp), Bias(t, 0.5) == t exactly; increasing in t.
// Domain (asserted): t in [0, 1], b in (0, 1). The thesis uses b as small as 0.0005.
double Bias(double t, double b);

// The same in two steps, for callers that bias many values with one b: BiasExponent(b)
// is log(b) / log(0.5), and BiasWith(t, BiasExponent(b)) == Bias(t, b) bit for bit (the
// same operations on the same values). Domains as Bias.
double BiasExponent(double b);
double BiasWith(double t, double exponent);

// Gain(t, g) (Fig. 2.9): Bias(2t, 1 - g) / 2 for t < 0.5, else 1 - Bias(2 - 2t, 1 - g) / 2.
// An S-curve (g > 0.5 pushes values towards 0 and 1, g < 0.5 towards the middle)
// with Gain(0, g) == 0, Gain(0.5, g) == 0.5, Gain(1, g) == 1, Gain(t, 0.5) == t,
// Gain(1 - t, g) == 1 - Gain(t, g) up to rounding; increasing in t.
// Domain (asserted): t in [0, 1], g in (0, 1).
double Gain(double t, double g);

}  // namespace cave
