#pragma once

#include <ostream>
#include <string>

#include <mujoco/mujoco.h>

#include "cfmpc/mujoco/mujoco_renderer.hpp"

namespace cfmpc {

// Turns a simulation into a video: frames at a fixed rate of simulated time, written as
// DIRECTORY/frame_00000.png, frame_00001.png, ..., then put together with ffmpeg where it is
// installed. The frames stay, so a video can also be made later, or elsewhere.
class FrameRecorder {
 public:
  // Creates the directory if needed. `log`, if not null, receives what finish() did and why.
  // Throws std::invalid_argument for a frame rate that is not positive and std::runtime_error
  // when the directory cannot be created.
  FrameRecorder(MujocoRenderer& renderer, const std::string& directory, double frame_rate = 25.0,
                std::ostream* log = nullptr);

  // Renders and writes a frame if `time` [s] has reached the next frame time; the first call sets
  // time zero of the video. When a step jumps over several frame times, the frame is written for
  // each of them, so the video keeps the simulation's pace. Returns how many frames it wrote.
  int record(double time, const mjData* data);

  // Assembles the frames into an H.264 MP4 at `video_path`, by default DIRECTORY/../NAME.mp4 where
  // NAME is the directory's name. Returns whether the video was made; it is not when ffmpeg is not
  // on PATH, when there are no frames, or when ffmpeg fails: each is said on the log, not thrown.
  bool finish(const std::string& video_path = "");

  int frameCount() const { return frame_count_; }
  const std::string& directory() const { return directory_; }
  std::string defaultVideoPath() const;

 private:
  MujocoRenderer& renderer_;
  std::string directory_;
  double frame_rate_;  // [frames/s] of simulated time
  std::ostream* log_;
  bool started_ = false;
  double start_time_ = 0.0;  // [s] simulated time of frame 0
  int frame_count_ = 0;
};

}  // namespace cfmpc
