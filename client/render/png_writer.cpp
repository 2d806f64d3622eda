#include "client/render/png_writer.h"

#include <png.h>

#include <cstring>
#include <limits>

namespace cave {

static_assert(sizeof(Rgb8) == 3, "pixels are passed to libpng as packed RGB bytes");

Status WritePng(const Image& image, const std::string& path) {
  const auto fail = [&](const std::string& why) {
    return Unexpected("cannot write " + path + ": " + why);
  };
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
    return fail("empty or inconsistent image");
  }
  if (image.width > std::numeric_limits<png_int_32>::max() / 3) return fail("image too wide");

  // The simplified libpng API: no setjmp here, and on failure it removes the file.
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&png, path.c_str(), /*convert_to_8bit=*/0,
                                         image.pixels.data(), /*row_stride=*/0,
                                         /*colormap=*/nullptr);
  const std::string message = png.message;  // filled by libpng on failure
  png_image_free(&png);
  if (ok == 0) return fail(message);
  return OkStatus();
}

}  // namespace cave
