#include "common/distribution/shape_distance_batch.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/distribution/shape_distance.h"
#include "common/noise/noise_batch.h"
#include "common/noise/prng.h"

namespace cave {
namespace {

// One of each type, off the axes (a tilted cylinder axis, a capsule along a diagonal)
// and a degenerate capsule (a = b: the scalar code's len2 == 0 branch).
std::vector<Shape> TestShapes() {
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 1.0, -0.2));
  return {Sphere{{1.5, -2.0, 0.25}, 3.0},
          Ellipsoid{{0.5, 0.5, -1.0}, {4.0, 2.5, 1.75}},
          Box{{-1.0, 0.0, 2.0}, {2.0, 3.5, 1.25}},
          Cylinder{{0.0, 1.0, 0.0}, axis, 3.0, 1.5},
          Capsule{{-3.0, -1.0, 0.5}, {2.5, 3.0, -1.5}, 1.25},
          Capsule{{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, 2.0}};
}

struct Points {
  std::vector<double> c[9];  // x, y, z, cube lo, cube hi
  size_t size() const { return c[0].size(); }
  ShapePoints View() const {
    return {c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(),
            c[5].data(), c[6].data(), c[7].data(), c[8].data()};
  }
};

// Points in and around the shapes, each in a cube of 0.5 m around it (some cubes miss
// the test box), and starting values of t across [0, 1].
void MakePoints(int count, Points* p, std::vector<double>* t) {
  Prng prng(17);
  for (int i = 0; i < count; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = -5.0 + 10.0 * prng.Uniform01();
      p->c[a].push_back(v);
      p->c[3 + a].push_back(v - 0.25);
      p->c[6 + a].push_back(v + 0.25);
    }
    t->push_back(i % 5 == 0 ? 1.0 : prng.Uniform01());
  }
}

double Scalar(const Shape& shape, double core, double bound, const glm::dvec3& lo,
              const glm::dvec3& hi, const Points& p, size_t k, double t) {
  const bool meets = lo.x <= p.c[6][k] && p.c[3][k] <= hi.x && lo.y <= p.c[7][k] &&
                     p.c[4][k] <= hi.y && lo.z <= p.c[8][k] && p.c[5][k] <= hi.z;
  if (!(bound < t) || !meets) return t;
  const glm::dvec3 q(p.c[0][k], p.c[1][k], p.c[2][k]);
  const double d = std::visit([&](const auto& s) { return ShapeDistance(s, q); }, shape);
  return std::min(t, RemapDistance(d, core));
}

struct TargetGuard {
  ~TargetGuard() { ForceNoiseBatchTargetForTest(""); }
};

#if defined(__SANITIZE_ADDRESS__)
constexpr int kPoints = 1 << 12;
#else
constexpr int kPoints = 1 << 16;
#endif

// Every lane's t is the scalar expression's, bit for bit, on every target, for every
// shape type, with and without a bound and a box (and an odd count: a tail).
TEST(ShapeDistanceBatchTest, BitIdenticalToScalarOnEveryTarget) {
  const TargetGuard guard;
  Points p;
  std::vector<double> t0;
  MakePoints(kPoints + 3, &p, &t0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Limits {
    double bound;
    glm::dvec3 lo, hi;
  };
  const Limits limits[] = {{-kInf, glm::dvec3(-kInf), glm::dvec3(kInf)},
                           {0.35, glm::dvec3(-4.0, -3.0, -5.0), glm::dvec3(3.0, 6.0, 2.0)}};
  for (const std::string& target : NoiseBatchTargets()) {
    ASSERT_TRUE(ForceNoiseBatchTargetForTest(target));
    for (const Shape& shape : TestShapes()) {
      for (const Limits& l : limits) {
        for (double core : {0.0, 0.4}) {
          std::vector<double> t = t0;
          LowerToShape(shape, core, l.bound, l.lo, l.hi, p.View(), p.size(), t.data());
          size_t differences = 0, lowered = 0, kept = 0;
          for (size_t k = 0; k < p.size(); ++k) {
            const double want = Scalar(shape, core, l.bound, l.lo, l.hi, p, k, t0[k]);
            differences += std::memcmp(&want, &t[k], sizeof(double)) != 0;
            (want < t0[k] ? lowered : kept) += 1;
          }
          EXPECT_EQ(differences, 0u) << target << " shape " << shape.index() << " core " << core;
          // Both outcomes occur: the check sees lowered values and kept ones.
          EXPECT_GT(lowered, p.size() / 200) << target << " shape " << shape.index();
          EXPECT_GT(kept, p.size() / 200) << target << " shape " << shape.index();
        }
      }
    }
  }
}

// Any count, from none to a few vectors and a tail; nothing past n is written.
TEST(ShapeDistanceBatchTest, AnyCount) {
  Points p;
  std::vector<double> t0;
  MakePoints(40, &p, &t0);
  const Shape shape = Sphere{{0.0, 0.0, 0.0}, 6.0};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t n = 0; n <= 37; ++n) {
    std::vector<double> t = t0;
    LowerToShape(shape, 0.2, -kInf, glm::dvec3(-kInf), glm::dvec3(kInf), p.View(), n, t.data());
    for (size_t k = 0; k < n; ++k) {
      const double want =
          Scalar(shape, 0.2, -kInf, glm::dvec3(-kInf), glm::dvec3(kInf), p, k, t0[k]);
      ASSERT_EQ(std::memcmp(&want, &t[k], sizeof(double)), 0) << n << " " << k;
    }
    for (size_t k = n; k < t.size(); ++k) ASSERT_EQ(t[k], t0[k]) << "wrote past n = " << n;
  }
}

}  // namespace
}  // namespace cave
