#include "client/render/png_writer.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/common/base/failure_reason.h"

namespace cave {
namespace {

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CAVE_TEST_TMPDIR) / "png_writer";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Image Gradient() {
  Image image(64, 48);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) image.At(x, y) = {uint8_t(4 * x), uint8_t(5 * y), 128};
  }
  return image;
}

TEST(PngWriterTest, WritesAPngFile) {
  const std::string path = TempPath("gradient.png");
  const Status written = WritePng(Gradient(), path);
  ASSERT_TRUE(written) << written.error();
  const std::string bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR: width and height big endian at bytes 16..23, then bit depth 8, colour type 2.
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(bytes.substr(16, 8), std::string("\0\0\0\x40\0\0\0\x30", 8));
  EXPECT_EQ(bytes[24], 8);
  EXPECT_EQ(bytes[25], 2);
  // Same image, same bytes.
  const std::string again = TempPath("gradient_again.png");
  const Status written_again = WritePng(Gradient(), again);
  ASSERT_TRUE(written_again) << written_again.error();
  EXPECT_EQ(ReadBytes(again), bytes);
}

TEST(PngWriterTest, FailsCleanly) {
  const std::string bad = TempPath("no/such/dir/x.png");
  std::string error = testing::FailureReason(WritePng(Gradient(), bad));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find(bad), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
  error = testing::FailureReason(WritePng(Image{}, TempPath("empty.png")));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(TempPath("empty.png")));
  Image broken = Gradient();
  broken.pixels.pop_back();
  EXPECT_FALSE(WritePng(broken, TempPath("broken.png")));
}

}  // namespace
}  // namespace cave
