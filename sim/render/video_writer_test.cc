#include "sim/render/video_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace naowalk::render {
namespace {

namespace fs = std::filesystem;

// H.264 at crf 20 keeps flat colour areas within a few levels; 24 leaves room for the
// RGB -> yuv420p -> RGB round trip at colour edges averaged over a half image.
constexpr double kColourTolerance = 24.0;

bool HaveFfmpeg() {
  return std::system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") == 0;
}

// Standard output of a shell command.
std::string RunCommand(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

// "width,height,frames" as ffprobe reports the first video stream, after decoding it.
std::string Probe(const std::string& path) {
  std::string out = RunCommand(
      "ffprobe -v error -count_frames -select_streams v:0 "
      "-show_entries stream=width,height,nb_read_frames -of csv=p=0 '" +
      path + "'");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// Left half red, right half blue; a frame counter in the top-left pixel row varies frames.
Image TwoColourFrame(int width, int height, int index) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      uint8_t* p = &image.rgb[3 * (static_cast<size_t>(row) * width + col)];
      const bool left = col < width / 2;
      p[0] = left ? 220 : 20;
      p[1] = static_cast<uint8_t>(row == 0 && col < index ? 200 : 30);
      p[2] = left ? 20 : 220;
    }
  }
  return image;
}

class RenderVideoWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("naowalk_render_video_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Files in the test directory, to prove no partial or log file is left behind.
  int FileCount() const {
    int n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(RenderVideoWriterTest, TwoSecondsAt25FpsDecodeTo50Frames) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not on PATH";
  const std::string path = (dir_ / "walk.mp4").string();
  VideoWriter writer(path, 320, 240, 25.0);
  for (int i = 0; i < 50; ++i) writer.AddFrame(TwoColourFrame(320, 240, i));
  EXPECT_FALSE(fs::exists(path));  // nothing published before Close()
  writer.Close();
  EXPECT_EQ(writer.frames_written(), 50);
  EXPECT_EQ(Probe(path), "320,240,50");
  EXPECT_EQ(FileCount(), 1);
  // Duration: 50 frames at 25 fps.
  const std::string duration = RunCommand(
      "ffprobe -v error -select_streams v:0 -show_entries "
      "stream=duration -of csv=p=0 '" +
      path + "'");
  EXPECT_NEAR(std::atof(duration.c_str()), 2.0, 0.05) << duration;
}

TEST_F(RenderVideoWriterTest, OddSizeIsPaddedToEvenAndKeepsItsColours) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not on PATH";
  const std::string path = (dir_ / "odd.mp4").string();
  {
    VideoWriter writer(path, 321, 241, 25.0);
    for (int i = 0; i < 10; ++i) writer.AddFrame(TwoColourFrame(321, 241, i));
    writer.Close();
  }
  EXPECT_EQ(Probe(path), "322,242,10");

  // Decode the last frame and compare the mean colour of each half with what was sent.
  const std::string raw =
      RunCommand("ffmpeg -v error -sseof -0.04 -i '" + path + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -");
  ASSERT_EQ(raw.size(), 322u * 242u * 3u);
  double left[3] = {0, 0, 0}, right[3] = {0, 0, 0}, pad_max = 0;
  int n_left = 0, n_right = 0;
  for (int row = 10; row < 231; ++row) {
    for (int col = 10; col < 311; ++col) {
      if (col > 150 && col < 170) continue;  // chroma bleeds across the edge
      const unsigned char* p = reinterpret_cast<const unsigned char*>(&raw[3 * (row * 322 + col)]);
      double* sum = col < 160 ? left : right;
      for (int ch = 0; ch < 3; ++ch) sum[ch] += p[ch];
      ++(col < 160 ? n_left : n_right);
    }
    const unsigned char* pad = reinterpret_cast<const unsigned char*>(&raw[3 * (row * 322 + 321)]);
    for (int ch = 0; ch < 3; ++ch) pad_max = std::max(pad_max, static_cast<double>(pad[ch]));
  }
  EXPECT_NEAR(left[0] / n_left, 220, kColourTolerance);
  EXPECT_NEAR(left[2] / n_left, 20, kColourTolerance);
  EXPECT_NEAR(right[0] / n_right, 20, kColourTolerance);
  EXPECT_NEAR(right[2] / n_right, 220, kColourTolerance);
  // The padded column is black, apart from chroma bleeding from the blue next to it.
  EXPECT_LT(pad_max, 160);
}

TEST_F(RenderVideoWriterTest, UnwritableDirectoryThrowsNamingThePath) {
  const std::string path = "/nonexistent/dir/out.mp4";
  try {
    VideoWriter writer(path, 320, 240, 25.0);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir"), std::string::npos) << e.what();
  }
}

TEST_F(RenderVideoWriterTest, DestroyingWithoutCloseLeavesNothing) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not on PATH";
  const std::string path = (dir_ / "abandoned.mp4").string();
  {
    VideoWriter writer(path, 64, 48, 25.0);
    for (int i = 0; i < 5; ++i) writer.AddFrame(TwoColourFrame(64, 48, i));
  }
  EXPECT_EQ(FileCount(), 0);
}

TEST_F(RenderVideoWriterTest, FfmpegFailureThrowsAndLeavesNothing) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not on PATH";
  // ffmpeg cannot pick a muxer for this extension and exits non-zero; the writes that
  // follow hit a closed pipe, which must be an exception, not a SIGPIPE death.
  const std::string path = (dir_ / "out.notavideoformat").string();
  bool threw = false;
  try {
    VideoWriter writer(path, 320, 240, 25.0);
    for (int i = 0; i < 200; ++i) writer.AddFrame(TwoColourFrame(320, 240, i));
    writer.Close();
  } catch (const std::runtime_error& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(threw);
  EXPECT_EQ(FileCount(), 0);
}

TEST_F(RenderVideoWriterTest, MisuseThrows) {
  EXPECT_THROW(VideoWriter((dir_ / "a.mp4").string(), 10, 240, 25.0), std::invalid_argument);
  EXPECT_THROW(VideoWriter((dir_ / "a.mp4").string(), 320, 240, 0.0), std::invalid_argument);
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not on PATH";
  VideoWriter writer((dir_ / "b.mp4").string(), 320, 240, 25.0);
  EXPECT_THROW(writer.AddFrame(TwoColourFrame(322, 240, 0)), std::invalid_argument);
  EXPECT_THROW(writer.Close(), std::runtime_error);  // no frames
  EXPECT_THROW(writer.AddFrame(TwoColourFrame(320, 240, 0)), std::logic_error);
  EXPECT_EQ(FileCount(), 0);
}

}  // namespace
}  // namespace naowalk::render
