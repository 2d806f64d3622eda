// A picture of request latency over a load run (`cave-client load --plot`): every
// region-complete sample as a dot at (time the request was sent, latency), y on a log
// scale with decade ticks, x in seconds, horizontal lines at p50, p90 and p99, a legend
// and a title. Drawn into an Image (client/render/image.h) with the built-in font
// (client/render/bitmap_font.h); the caller writes it with WritePng.
//
// Thread safety: pure function.
#pragma once

#include <string>
#include <vector>

#include "client/load_client.h"
#include "client/render/image.h"

namespace cave {

struct LatencyPercentiles {
  double p50 = 0, p90 = 0, p99 = 0, max = 0;  // milliseconds
};

inline constexpr int kPlotWidth = 960, kPlotHeight = 540;

// The plot of `samples` over [0, duration_s] with the lines of `p`, titled `title`.
// With no samples the axes and the legend are drawn and the title says so.
Image PlotLatency(const std::vector<LatencySample>& samples, const LatencyPercentiles& p,
                  double duration_s, const std::string& title);

}  // namespace cave
