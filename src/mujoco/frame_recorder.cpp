#include "cfmpc/mujoco/frame_recorder.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace cfmpc {
namespace {

// Simulated time is a sum of steps (0.001 s added 40 times is not exactly 0.04), so a frame time
// counts as reached within this tolerance [s], far below any step.
constexpr double kTimeTolerance = 1e-9;

std::string frameName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05d.png", index);
  return name;
}

// For /bin/sh: single quotes keep everything literal, and a single quote is closed, escaped, reopened.
std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char character : text) {
    if (character == '\'') {
      quoted += "'\\''";
    } else {
      quoted += character;
    }
  }
  return quoted + "'";
}

bool ffmpegOnPath() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

}  // namespace

FrameRecorder::FrameRecorder(MujocoRenderer& renderer, const std::string& directory, double frame_rate,
                             std::ostream* log)
    : renderer_(renderer), directory_(directory), frame_rate_(frame_rate), log_(log) {
  if (!(frame_rate > 0.0)) {
    throw std::invalid_argument("FrameRecorder: frame rate " + std::to_string(frame_rate) +
                                " frames/s, expected positive");
  }
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_)) {
    throw std::runtime_error("FrameRecorder: cannot create the frame directory " + directory_ + ": " +
                             error.message());
  }
}

int FrameRecorder::record(double time, const mjData* data) {
  if (!started_) {
    started_ = true;
    start_time_ = time;
  }
  const auto frame_time = [this](int index) { return start_time_ + index / frame_rate_; };
  if (time + kTimeTolerance < frame_time(frame_count_)) return 0;
  renderer_.render(data);
  int written = 0;
  do {
    renderer_.writePng((std::filesystem::path(directory_) / frameName(frame_count_)).string());
    ++frame_count_;
    ++written;
  } while (time + kTimeTolerance >= frame_time(frame_count_));
  return written;
}

std::string FrameRecorder::defaultVideoPath() const {
  std::filesystem::path frames = std::filesystem::path(directory_).lexically_normal();
  if (frames.filename().empty()) frames = frames.parent_path();  // "dir/" names "dir"
  return (frames.parent_path() / (frames.filename().string() + ".mp4")).string();
}

bool FrameRecorder::finish(const std::string& video_path) {
  const std::string video = video_path.empty() ? defaultVideoPath() : video_path;
  const auto say = [this](const std::string& message) {
    if (log_ != nullptr) *log_ << "FrameRecorder: " << message << '\n';
  };
  if (frame_count_ == 0) {
    say("no frames recorded, so no video " + video);
    return false;
  }
  if (!ffmpegOnPath()) {
    say("ffmpeg is not on PATH, so no video; the " + std::to_string(frame_count_) + " frames are in " + directory_);
    return false;
  }
  // -frames:v stops at this run's frames where an older run left more in the directory; the pad
  // filter rounds the size up to even, which H.264 in yuv420p (the format players accept) needs.
  std::ostringstream command;
  command.precision(17);
  command << "ffmpeg -nostdin -y -loglevel error -framerate " << frame_rate_ << " -i "
          << shellQuoted((std::filesystem::path(directory_) / "frame_%05d.png").string()) << " -frames:v "
          << frame_count_ << " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p "
          << shellQuoted(video);
  if (std::system(command.str().c_str()) != 0) {
    say("ffmpeg failed to make " + video + " from the frames in " + directory_ + " (command: " + command.str() + ")");
    return false;
  }
  say("wrote " + video + " (" + std::to_string(frame_count_) + " frames)");
  return true;
}

}  // namespace cfmpc
