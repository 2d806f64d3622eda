// An 8-bit RGB picture: the renderer's output and the PNG writer's input.
//
// Ownership: the Image owns its pixels. Thread safety: a const Image may be read from
// any number of threads; writers need exclusive access.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cave {

struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

struct Image {
  Image() = default;
  // A width x height image filled with `fill`. Precondition (asserted): sizes >= 0.
  Image(int w, int h, Rgb8 fill = {})
      : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h), fill) {
    assert(w >= 0 && h >= 0);
  }

  // Pixel (x, y), x to the right and y downward from the top-left corner.
  // Precondition (asserted): inside the image.
  Rgb8& At(int x, int y) {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return pixels[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)];
  }
  const Rgb8& At(int x, int y) const { return const_cast<Image*>(this)->At(x, y); }

  friend bool operator==(const Image&, const Image&) = default;

  int width = 0;
  int height = 0;
  std::vector<Rgb8> pixels;  // row-major, top row first, width * height entries
};

}  // namespace cave
