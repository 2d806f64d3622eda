#include "client/latency_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/render/bitmap_font.h"

namespace cave {
namespace {

constexpr Rgb8 kBackground{255, 255, 255}, kAxis{40, 40, 40}, kGrid{225, 225, 225};
constexpr Rgb8 kDot{60, 110, 200}, kP50{30, 160, 60}, kP90{230, 150, 0}, kP99{210, 40, 40};
// Plot area inside the picture (room for tick labels left and below, title above).
constexpr int kLeft = 90, kRight = 30, kTop = 50, kBottom = 60;

void Put(Image* im, int x, int y, Rgb8 c) {
  if (x >= 0 && x < im->width && y >= 0 && y < im->height) im->At(x, y) = c;
}

void HLine(Image* im, int x0, int x1, int y, Rgb8 c) {
  for (int x = x0; x <= x1; ++x) Put(im, x, y, c);
}

void VLine(Image* im, int x, int y0, int y1, Rgb8 c) {
  for (int y = y0; y <= y1; ++y) Put(im, x, y, c);
}

std::string Format(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

}  // namespace

Image PlotLatency(const std::vector<LatencySample>& samples, const LatencyPercentiles& p,
                  double duration_s, const std::string& title) {
  Image im(kPlotWidth, kPlotHeight, kBackground);
  const int x0 = kLeft, x1 = kPlotWidth - kRight, y0 = kTop, y1 = kPlotHeight - kBottom;
  // Whole decades around the data, at least 1 ms .. 1 s.
  double lo = 1, hi = 1000;
  for (const LatencySample& s : samples) {
    if (s.ms > 0) lo = std::min(lo, s.ms);
    hi = std::max(hi, s.ms);
  }
  const int dlo = static_cast<int>(std::floor(std::log10(lo)));
  const int dhi = std::max(dlo + 1, static_cast<int>(std::ceil(std::log10(hi))));
  const double span = duration_s > 0 ? duration_s : 1;
  auto xs = [&](double t) {
    return x0 + static_cast<int>(std::lround(std::clamp(t / span, 0.0, 1.0) * (x1 - x0)));
  };
  auto ys = [&](double ms) {
    const double f = (std::log10(std::max(ms, std::pow(10.0, dlo))) - dlo) / (dhi - dlo);
    return y1 - static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * (y1 - y0)));
  };
  // Grid and ticks: decades on y, about ten steps of 1, 2 or 5 x 10^k seconds on x.
  for (int d = dlo; d <= dhi; ++d) {
    const int y = ys(std::pow(10.0, d));
    HLine(&im, x0, x1, y, kGrid);
    const std::string label = Format(std::pow(10.0, d));
    DrawText(&im, x0 - 8 - TextWidth(label, 2), y - kGlyphHeight, label, kAxis, 2);
  }
  const double raw = span / 10, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? mag : raw / mag < 5 ? 2 * mag : 5 * mag;
  for (int k = 0; k * step <= span + 1e-9 && k <= 20; ++k) {
    const int x = xs(k * step);
    VLine(&im, x, y0, y1, kGrid);
    VLine(&im, x, y1, y1 + 5, kAxis);
    const std::string label = Format(k * step);
    DrawText(&im, x - TextWidth(label, 2) / 2, y1 + 10, label, kAxis, 2);
  }
  for (const LatencySample& s : samples) {
    const int x = xs(s.at_s), y = ys(s.ms);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) Put(&im, x + dx, y + dy, kDot);
    }
  }
  const struct {
    const char* name;
    double ms;
    Rgb8 colour;
  } lines[] = {{"p50", p.p50, kP50}, {"p90", p.p90, kP90}, {"p99", p.p99, kP99}};
  int legend_y = y0 + 8;
  // The legend on a white box, so grid and data do not run through its text.
  for (int y = legend_y - 6; y < legend_y + 3 * 20; ++y)
    HLine(&im, x1 - 208, x1 - 4, y, kBackground);
  for (const auto& line : lines) {
    if (!samples.empty()) {
      const int y = ys(line.ms);
      HLine(&im, x0, x1, y, line.colour);
      HLine(&im, x0, x1, y + 1, line.colour);
    }
    const std::string text = std::string(line.name) + " " + Format(line.ms) + " ms";
    HLine(&im, x1 - 200, x1 - 180, legend_y + 6, line.colour);
    HLine(&im, x1 - 200, x1 - 180, legend_y + 7, line.colour);
    DrawText(&im, x1 - 172, legend_y, text, kAxis, 2);
    legend_y += 20;
  }
  HLine(&im, x0, x1, y1, kAxis);
  VLine(&im, x0, y0, y1, kAxis);
  const std::string heading =
      "region latency (ms, log) - " + title +
      (samples.empty() ? " - no samples" : " - " + std::to_string(samples.size()) + " requests");
  DrawText(&im, x0, 16, heading, kAxis, 2);
  DrawText(&im, (x0 + x1) / 2 - TextWidth("time (s)", 2) / 2, kPlotHeight - 22, "time (s)", kAxis,
           2);
  return im;
}

}  // namespace cave
