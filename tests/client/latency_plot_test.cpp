// The latency plot and its font (client/latency_plot.h, client/render/bitmap_font.h):
// the picture has its size, dots where the samples are (and none without samples),
// percentile lines in their colours, and text is drawn where asked.
#include "client/latency_plot.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "client/render/bitmap_font.h"

namespace cave {
namespace {

size_t Count(const Image& im, Rgb8 c) {
  return static_cast<size_t>(std::count(im.pixels.begin(), im.pixels.end(), c));
}

constexpr Rgb8 kDot{60, 110, 200}, kP99{210, 40, 40};

TEST(LatencyPlotTest, DrawsSamplesAndPercentileLines) {
  std::vector<LatencySample> samples;
  for (int i = 0; i < 100; ++i) samples.push_back({i * 0.1, 1.0 + i});
  const Image im = PlotLatency(samples, {50, 90, 99, 100}, 10, "test");
  EXPECT_EQ(im.width, kPlotWidth);
  EXPECT_EQ(im.height, kPlotHeight);
  EXPECT_GT(Count(im, kDot), 100u);
  EXPECT_GT(Count(im, kP99), static_cast<size_t>(kPlotWidth / 2));  // a line across
  const Image empty = PlotLatency({}, {}, 10, "test");
  EXPECT_EQ(Count(empty, kDot), 0u);
  EXPECT_NE(im, empty);
}

TEST(BitmapFontTest, DrawsInkInsideItsBoxOnly) {
  Image im(40, 20, {255, 255, 255});
  const Rgb8 ink{0, 0, 0};
  DrawText(&im, 2, 3, "p9", ink, 2);
  EXPECT_EQ(TextWidth("p9", 2), 22);
  size_t inside = 0, outside = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const bool in_box = x >= 2 && x < 2 + 22 && y >= 3 && y < 3 + 14;
      if (im.At(x, y) == ink) ++(in_box ? inside : outside);
    }
  }
  EXPECT_GT(inside, 20u);
  EXPECT_EQ(outside, 0u);
  // Off-image text is clipped, not a crash.
  DrawText(&im, -100, -100, "clipped", ink, 3);
  DrawText(&im, 38, 18, "x", ink, 3);
}

}  // namespace
}  // namespace cave
