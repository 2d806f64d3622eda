// A tiny built-in 5 x 7 pixel font for labels on generated pictures (latency plots):
// digits, A-Z (lower case is drawn as upper case) and . , - : ( ) / % and space; any
// other character is drawn as a hollow box. Glyphs are from the classic 5 x 7 dot-matrix
// character set, one cell of kGlyphAdvance pixels per character.
//
// Thread safety: pure functions (writes only the given image).
#pragma once

#include <string>

#include "client/render/image.h"

namespace cave {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Draws `text` with its top-left corner at (x, y), each font pixel a scale x scale
// square; pixels outside the image are skipped. Precondition (asserted): scale >= 1.
void DrawText(Image* image, int x, int y, const std::string& text, Rgb8 colour, int scale = 1);

// Width in image pixels of `text` drawn at `scale`.
int TextWidth(const std::string& text, int scale = 1);

}  // namespace cave
