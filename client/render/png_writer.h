// PNG output of an Image through libpng (8-bit RGB, no ancillary chunks such as a time
// stamp, so equal images give equal files).
//
// Thread safety: no shared state; concurrent calls on different paths are safe.
#pragma once

#include <string>

#include "client/render/image.h"
#include "common/base/expected.h"

namespace cave {

// Writes `image` to `path`, replacing any file there. On failure (an empty or
// inconsistent image, I/O error) returns a reason naming the path ("cannot write PATH:
// why") and leaves no partial file behind.
Status WritePng(const Image& image, const std::string& path);

}  // namespace cave
