// Encodes Images to an H.264 video by piping raw RGB frames to Debian's `ffmpeg`.
#pragma once

#include <sys/types.h>
#include <string>

#include "sim/render/image.h"

namespace naowalk::render {

// Writes frames to an H.264 (libx264, yuv420p) video; the container follows the file
// extension (".mp4", ".mkv", ...). yuv420p needs even sizes, so an odd width or height is
// padded by one black column or row on the right or bottom: 321x241 frames give a
// 322x242 video.
//
// Atomic: ffmpeg writes `<stem>.part<ext>` beside `path`, and Close() renames it to `path`
// only after ffmpeg exits with status 0. Destroying a writer without Close() discards the
// unfinished video (nothing appears at `path`), so a failure half way never publishes a
// truncated file. SIGPIPE is blocked in the calling thread while it writes to ffmpeg, so
// ffmpeg dying makes AddFrame throw instead of killing the process.
class VideoWriter {
 public:
  // Starts ffmpeg. `width` and `height` in pixels, in [16, 4096]; `fps` frames per
  // second, in (0, 1000].
  // Throws std::invalid_argument for bad sizes or fps; std::runtime_error naming the path
  // if its directory does not exist or is not writable, or ffmpeg cannot be started.
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Sends one frame. Throws std::invalid_argument if its size differs from the writer's;
  // std::logic_error after Close(); std::runtime_error (with ffmpeg's error output) if
  // ffmpeg has exited.
  void AddFrame(const Image& frame);

  // Finishes the video and renames it to `path`. Throws std::runtime_error if no frame was
  // added or ffmpeg fails (non-zero exit; its error output is in the message); the
  // partial file is then removed. Calling Close() again does nothing.
  void Close();

  int frames_written() const { return frames_written_; }

 private:
  // Closes the pipe, waits for ffmpeg and returns its error output if it failed, or an
  // empty string on exit status 0.
  std::string FinishFfmpeg();
  void Discard();

  std::string path_;
  std::string part_path_;
  std::string log_path_;
  int width_ = 0;
  int height_ = 0;
  int frames_written_ = 0;
  int pipe_fd_ = -1;
  pid_t pid_ = -1;
  bool closed_ = false;
};

}  // namespace naowalk::render
