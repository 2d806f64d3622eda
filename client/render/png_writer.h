// PNG output of an Image through libpng (8-bit RGB, no ancillary chunks such as a time
// stamp, so equal images give equal files).
//
// Thread safety: no shared state; concurrent calls on different paths are safe.
#pragma once

#include <string>

#include "client/render/image.h"

namespace cave {

// Writes `image` to `path`, replacing any file there. On failure (an empty or
// inconsistent image, I/O error) returns false, sets *error (if non-null) to a message
// naming the path and the reason, and leaves no partial file behind.
bool WritePng(const Image& image, const std::string& path, std::string* error);

}  // namespace cave
