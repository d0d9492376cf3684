#include "sim/render/video_writer.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace naowalk::render {
namespace {

// Longest tail of ffmpeg's error output quoted in an exception, characters.
constexpr size_t kMaxLogChars = 1500;

std::string Errno(int error) { return std::strerror(error); }

// The last kMaxLogChars of the file at `path` on one line; empty if it cannot be read.
std::string ReadTail(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.size() > kMaxLogChars) text = "..." + text.substr(text.size() - kMaxLogChars);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.pop_back();
  }
  // One line: ffmpeg's lines joined with "; ".
  std::string line;
  for (char c : text) {
    if (c == '\r') continue;
    line += c == '\n' ? std::string("; ") : std::string(1, c);
  }
  return line;
}

// Blocks SIGPIPE in this thread for its lifetime; a SIGPIPE raised meanwhile by a write to
// a closed pipe is consumed before the old mask returns, so it is never delivered.
class ScopedSigpipeBlock {
 public:
  ScopedSigpipeBlock() {
    sigemptyset(&sigpipe_);
    sigaddset(&sigpipe_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &sigpipe_, &old_mask_);
  }
  ~ScopedSigpipeBlock() {
    if (!was_pending_) {
      sigset_t pending;
      sigpending(&pending);
      if (sigismember(&pending, SIGPIPE) == 1) {
        const timespec zero{0, 0};
        while (sigtimedwait(&sigpipe_, nullptr, &zero) == -1 && errno == EINTR) {
        }
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  ScopedSigpipeBlock(const ScopedSigpipeBlock&) = delete;
  ScopedSigpipeBlock& operator=(const ScopedSigpipeBlock&) = delete;

 private:
  sigset_t sigpipe_;
  sigset_t old_mask_;
  bool was_pending_ = false;
};

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (width < 16 || width > 4096 || height < 16 || height > 4096) {
    throw std::invalid_argument("render: video: " + path +
                                ": size: expected WIDTHxHEIGHT with each in [16, 4096], got " + std::to_string(width) +
                                "x" + std::to_string(height));
  }
  if (!(fps > 0.0 && fps <= 1000.0)) {
    std::ostringstream out;
    out << "render: video: " << path << ": fps: expected a value in (0, 1000], got " << fps;
    throw std::invalid_argument(out.str());
  }

  // The directory must exist and be writable before ffmpeg starts.
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.empty()) {
    throw std::invalid_argument("render: video: \"" + path + "\": expected a file path, got a directory");
  }
  struct stat dir_stat {};
  if (stat(dir.c_str(), &dir_stat) != 0 || !S_ISDIR(dir_stat.st_mode)) {
    throw std::runtime_error("render: video: cannot write \"" + path + "\": directory \"" + dir + "\" does not exist");
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw std::runtime_error("render: video: cannot write \"" + path + "\": directory \"" + dir +
                             "\" is not writable: " + Errno(errno));
  }

  // Keep the extension on the partial file so ffmpeg picks the container from it.
  const size_t dot = name.rfind('.');
  const bool has_ext = dot != std::string::npos && dot > 0;
  const std::string stem = has_ext ? name.substr(0, dot) : name;
  const std::string ext = has_ext ? name.substr(dot) : "";
  const std::string dir_prefix = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  part_path_ = dir_prefix + stem + ".part" + ext;
  // ffmpeg's own messages go to the temporary directory, not beside the video: when the
  // video's disk fills, the reason ("No space left on device") must still have room.
  const char* tmpdir = std::getenv("TMPDIR");
  std::string log_template = std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") + "/naowalk-ffmpeg-XXXXXX.log";
  const int log_fd = mkostemps(log_template.data(), 4, O_CLOEXEC);
  if (log_fd < 0) {
    throw std::runtime_error("render: video: cannot create ffmpeg's log \"" + log_template + "\": " + Errno(errno));
  }
  log_path_ = log_template;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    const int error = errno;
    close(log_fd);
    unlink(log_path_.c_str());
    throw std::runtime_error("render: video: " + path + ": cannot create a pipe: " + Errno(error));
  }

  char fps_text[32];
  std::snprintf(fps_text, sizeof(fps_text), "%.9g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-nostats", "-loglevel", "error", "-y", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-s", size, "-r", fps_text, "-i", "-",
                                   // yuv420p needs even sizes: pad odd ones by one black column or row.
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
                                   "-crf", "20", "-pix_fmt", "yuv420p"};
  if (!has_ext) {
    args.push_back("-f");
    args.push_back("mp4");
  }
  args.push_back(part_path_);
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  // ffmpeg reads frames on stdin and writes its errors to the log.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  const int spawn_error = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  close(log_fd);
  if (spawn_error != 0) {
    close(fds[1]);
    unlink(log_path_.c_str());
    pid_ = -1;
    throw std::runtime_error("render: video: " + path +
                             ": cannot start ffmpeg (is it installed and on PATH?): " + Errno(spawn_error));
  }
  pipe_fd_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (!closed_) Discard();
}

void VideoWriter::AddFrame(const Image& frame) {
  if (closed_) {
    throw std::logic_error("render: video: " + path_ + ": AddFrame after Close() or a failure");
  }
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgb.size() != static_cast<size_t>(width_) * height_ * 3) {
    throw std::invalid_argument("render: video: " + path_ + ": frame: expected " + std::to_string(width_) + "x" +
                                std::to_string(height_) + " RGB, got " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + " with " + std::to_string(frame.rgb.size()) + " bytes");
  }
  int write_error = 0;
  {
    ScopedSigpipeBlock block;
    const uint8_t* data = frame.rgb.data();
    size_t left = frame.rgb.size();
    while (left > 0) {
      const ssize_t n = write(pipe_fd_, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        write_error = errno;
        break;
      }
      data += n;
      left -= static_cast<size_t>(n);
    }
  }
  if (write_error != 0) {
    closed_ = true;
    std::string why = FinishFfmpeg();
    if (why.empty()) why = "ffmpeg exited early";
    unlink(part_path_.c_str());
    unlink(log_path_.c_str());
    throw std::runtime_error("render: video: " + path_ + ": cannot send frame " + std::to_string(frames_written_) +
                             " to ffmpeg (" + Errno(write_error) + "): " + why);
  }
  ++frames_written_;
}

void VideoWriter::Close() {
  if (closed_) return;
  closed_ = true;
  if (frames_written_ == 0) {
    Discard();
    throw std::runtime_error("render: video: " + path_ + ": no frames were added");
  }
  const std::string why = FinishFfmpeg();
  if (!why.empty()) {
    unlink(part_path_.c_str());
    unlink(log_path_.c_str());
    throw std::runtime_error("render: video: " + path_ + ": " + why);
  }
  unlink(log_path_.c_str());
  if (std::rename(part_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    unlink(part_path_.c_str());
    throw std::runtime_error("render: video: cannot rename \"" + part_path_ + "\" to \"" + path_ +
                             "\": " + Errno(error));
  }
}

std::string VideoWriter::FinishFfmpeg() {
  if (pipe_fd_ >= 0) {
    close(pipe_fd_);
    pipe_fd_ = -1;
  }
  if (pid_ < 0) return "ffmpeg is not running";
  int status = 0;
  pid_t waited;
  do {
    waited = waitpid(pid_, &status, 0);
  } while (waited < 0 && errno == EINTR);
  const int wait_error = errno;
  pid_ = -1;
  std::string why;
  if (waited < 0) {
    why = "cannot get ffmpeg's exit status: " + Errno(wait_error);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    return "";
  } else if (WIFEXITED(status)) {
    why = "ffmpeg exited with status " + std::to_string(WEXITSTATUS(status));
  } else {
    why = "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status));
  }
  const std::string log = ReadTail(log_path_);
  return log.empty() ? why : why + ": " + log;
}

void VideoWriter::Discard() {
  closed_ = true;
  if (pid_ > 0) kill(pid_, SIGKILL);  // our own child; its output is thrown away
  FinishFfmpeg();
  unlink(part_path_.c_str());
  unlink(log_path_.c_str());
}

}  // namespace naowalk::render
