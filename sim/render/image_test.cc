#include "sim/render/image.h"

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace naowalk::render {
namespace {

namespace fs = std::filesystem;

// A pattern where every pixel differs from its neighbours, to catch row or channel swaps.
Image Pattern(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      uint8_t* p = &image.rgb[3 * (static_cast<size_t>(row) * width + col)];
      p[0] = static_cast<uint8_t>(col * 7 + row);
      p[1] = static_cast<uint8_t>(row * 3);
      p[2] = static_cast<uint8_t>(col ^ row);
    }
  }
  return image;
}

// Decodes an 8-bit RGB PNG with libpng's simplified API.
Image ReadPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << path;
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  EXPECT_TRUE(png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) << path;
  return image;
}

class RenderImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("naowalk_render_image_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderImageTest, PngRoundTripsExactlyAtOddSize) {
  const Image image = Pattern(321, 241);
  const std::string path = (dir_ / "pattern.png").string();
  WritePng(path, image);
  const Image read = ReadPng(path);
  EXPECT_EQ(read.width, 321);
  EXPECT_EQ(read.height, 241);
  EXPECT_EQ(read.rgb, image.rgb);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(RenderImageTest, OverwritesAnExistingFile) {
  const std::string path = (dir_ / "twice.png").string();
  WritePng(path, Pattern(20, 30));
  WritePng(path, Pattern(40, 16));
  EXPECT_EQ(ReadPng(path).rgb, Pattern(40, 16).rgb);
}

TEST_F(RenderImageTest, UnwritablePathThrowsNamingIt) {
  const std::string path = "/nonexistent/dir/out.png";
  try {
    WritePng(path, Pattern(16, 16));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(RenderImageTest, WrongBufferSizeThrows) {
  Image image = Pattern(16, 16);
  image.rgb.pop_back();
  EXPECT_THROW(WritePng((dir_ / "bad.png").string(), image), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
}

}  // namespace
}  // namespace naowalk::render
