#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace cfmpc {

// What a MujocoRenderer draws: the image size and a fixed free camera. The defaults frame a 1 m
// arm standing at the origin.
struct RenderSettings {
  int width = 640;                                // [px], at most the model's <visual><global offwidth>
  int height = 480;                               // [px], at most the model's offheight
  std::array<double, 3> lookat{0.3, 0.0, 0.5};    // [m] world point at the image centre
  double distance = 2.0;                          // [m] from the camera to lookat
  double azimuth = 150.0;                         // [deg] about the world z axis
  double elevation = -20.0;                       // [deg], negative looks down
  double force_arrow_length_per_newton = 0.0075;  // [m/N] of a contact force's arrow: 20 N is 15 cm
};

// The OpenGL context could not be made (no EGL, no display, no usable driver). Callers may go on
// without images; any other error of the renderer is a std::runtime_error of a different type.
class RenderContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Offscreen images of a MuJoCo simulation, with its contact points and contact forces drawn, for
// videos of scenarios. It owns a headless OpenGL context made with EGL (the surfaceless platform
// where the driver offers it, so neither a display nor a GPU is needed) and the MuJoCo scene and
// render context. It keeps its own copy of the model (the force arrows are scaled in it) and of the
// data it draws, so render() leaves the caller's mjData untouched. Not for the real-time path: it
// allocates, and without a GPU the driver rasterises on the CPU.
class MujocoRenderer {
 public:
  // Throws std::invalid_argument for a null model or a size that is not positive,
  // std::runtime_error when the size exceeds the model's offscreen buffer, and RenderContextError
  // when the OpenGL context cannot be made.
  MujocoRenderer(const mjModel* model, const RenderSettings& settings = RenderSettings());
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // Draws the state in `data` (made for the model given at construction) and reads the image
  // back into pixels(). Throws std::invalid_argument for data of another model.
  void render(const mjData* data);

  // The last frame: height() rows of width() RGB pixels, the top row first; empty before render().
  const std::vector<unsigned char>& pixels() const { return pixels_; }
  int width() const { return settings_.width; }
  int height() const { return settings_.height; }
  const RenderSettings& settings() const { return settings_; }

  // Writes the last frame as a PNG file. Throws std::runtime_error if nothing was rendered yet or
  // the file cannot be written.
  void writePng(const std::string& path) const;

 private:
  struct Context;  // EGL and MuJoCo state, kept out of this header (EGL's headers bring X11's macros)

  RenderSettings settings_;
  std::unique_ptr<Context> context_;
  std::vector<unsigned char> pixels_;  // height x width x 3, top row first
};

}  // namespace cfmpc
