#include "cfmpc/mujoco/mujoco_renderer.hpp"

#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cfmpc/mujoco/png_image.hpp"

// Only EGL's own types are needed: without this, eglplatform.h includes Xlib.h and its macros.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace cfmpc {
namespace {

// Room for the arm, the obstacles and two geoms (point, arrow) per contact.
constexpr int kMaxSceneGeoms = 2000;

std::string eglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: {
      std::ostringstream name;
      name << "EGL error 0x" << std::hex << code;
      return name.str();
    }
  }
}

std::string lastEglError() { return eglErrorName(eglGetError()); }

bool hasExtension(const char* extensions, const std::string& name) {
  if (extensions == nullptr) return false;
  std::istringstream list(extensions);
  std::string word;
  while (list >> word) {
    if (word == name) return true;
  }
  return false;
}

// Mesa's surfaceless platform needs neither an X server nor a GPU (llvmpipe draws on the CPU).
// Other drivers (NVIDIA's) are headless on their default display.
EGLDisplay headlessDisplay() {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  eglGetError();  // EGL_BAD_DISPLAY there only means EGL 1.4 without client extensions
  if (hasExtension(client_extensions, "EGL_EXT_platform_base") &&
      hasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    const auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display != nullptr) {
      return get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

// MuJoCo's mjr_makeContext ends the process (mju_error) on an OpenGL older than 1.5 or without
// framebuffer and vertex buffer objects, so these are checked here first, where they can still be
// reported as an exception.
void checkOpenGl() {
  constexpr unsigned int kGlVendor = 0x1F00, kGlRenderer = 0x1F01, kGlVersion = 0x1F02, kGlExtensions = 0x1F03;
  using GetString = const unsigned char* (*)(unsigned int);
  const auto get_string = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  if (get_string == nullptr) {
    throw RenderContextError("MujocoRenderer: the EGL driver does not give glGetString (no OpenGL library)");
  }
  const auto text = [&](unsigned int name) {
    const unsigned char* value = get_string(name);
    return value == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(value));
  };
  const std::string version = text(kGlVersion);
  const std::string driver = text(kGlVendor) + " " + text(kGlRenderer);
  int major = 0, minor = 0;
  if (std::sscanf(version.c_str(), "%d.%d", &major, &minor) != 2 || major * 10 + minor < 15) {
    throw RenderContextError("MujocoRenderer: OpenGL '" + version + "' from " + driver +
                             ", MuJoCo needs at least 1.5");
  }
  const std::string extensions = text(kGlExtensions);
  for (const char* needed : {"GL_ARB_framebuffer_object", "GL_ARB_vertex_buffer_object"}) {
    if (!hasExtension(extensions.c_str(), needed)) {
      throw RenderContextError("MujocoRenderer: OpenGL " + version + " from " + driver + " lacks " + needed +
                               ", which MuJoCo needs");
    }
  }
}

}  // namespace

struct MujocoRenderer::Context {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext gl = EGL_NO_CONTEXT;
  mjModel* model = nullptr;  // the caller's model with the force arrows scaled
  mjData* data = nullptr;    // the state being drawn, copied from the caller's
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext render;
  bool scene_made = false;
  bool render_made = false;
  std::vector<unsigned char> bottom_up;  // height x width x 3 as OpenGL reads it, bottom row first

  Context() {
    mjv_defaultScene(&scene);
    mjv_defaultOption(&option);
    mjr_defaultContext(&render);
  }

  bool makeCurrent() const {
    return eglGetCurrentContext() == gl || eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl) == EGL_TRUE;
  }

  // The display is not terminated: EGL has one display per platform in the process, shared by
  // every renderer, and eglTerminate would invalidate the contexts of the others.
  ~Context() {
    if (render_made && makeCurrent()) mjr_freeContext(&render);
    if (scene_made) mjv_freeScene(&scene);
    if (gl != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == gl) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, gl);
    }
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

MujocoRenderer::MujocoRenderer(const mjModel* model, const RenderSettings& settings)
    : settings_(settings), context_(std::make_unique<Context>()) {
  if (model == nullptr) throw std::invalid_argument("MujocoRenderer: no model (null pointer)");
  if (settings.width <= 0 || settings.height <= 0) {
    throw std::invalid_argument("MujocoRenderer: image size " + std::to_string(settings.width) + " x " +
                                std::to_string(settings.height) + " px, expected both positive");
  }
  if (settings.width > model->vis.global.offwidth || settings.height > model->vis.global.offheight) {
    throw std::runtime_error("MujocoRenderer: image size " + std::to_string(settings.width) + " x " +
                             std::to_string(settings.height) + " px exceeds the model's offscreen buffer " +
                             std::to_string(model->vis.global.offwidth) + " x " +
                             std::to_string(model->vis.global.offheight) +
                             " px; raise <visual><global offwidth=... offheight=...> in the model");
  }
  if (!(settings.force_arrow_length_per_newton > 0.0)) {
    throw std::invalid_argument("MujocoRenderer: force_arrow_length_per_newton " +
                                std::to_string(settings.force_arrow_length_per_newton) + " m/N, expected positive");
  }

  Context& c = *context_;
  c.model = mj_copyModel(nullptr, model);
  // MuJoCo makes a contact force f an arrow geom of size[2] = |f| * map.force / meanmass, and draws
  // arrows half their size[2] long.
  c.model->vis.map.force =
      static_cast<float>(2.0 * settings.force_arrow_length_per_newton * c.model->stat.meanmass);
  c.data = mj_makeData(c.model);

  c.display = headlessDisplay();
  if (c.display == EGL_NO_DISPLAY) {
    throw RenderContextError("MujocoRenderer: no EGL display (surfaceless platform): " + lastEglError() +
                             " (is an EGL vendor library installed? Debian: libegl-mesa0)");
  }
  EGLint egl_major = 0, egl_minor = 0;
  if (eglInitialize(c.display, &egl_major, &egl_minor) != EGL_TRUE) {
    throw RenderContextError("MujocoRenderer: EGL display cannot be initialised: " + lastEglError() +
                             " (without a GPU, Mesa needs its software rasteriser, Debian: libgl1-mesa-dri)");
  }
  // MuJoCo draws into its own framebuffer object, so the config only has to allow a desktop
  // OpenGL context; no surface is ever made (EGL_KHR_surfaceless_context).
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                      EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  if (eglChooseConfig(c.display, config_attributes, &config, 1, &config_count) != EGL_TRUE || config_count < 1) {
    throw RenderContextError("MujocoRenderer: no EGL config for desktop OpenGL with 8-bit RGB and a 24-bit depth: " +
                             lastEglError());
  }
  // MuJoCo's renderer uses the fixed-function pipeline: the default, compatibility profile.
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw RenderContextError("MujocoRenderer: EGL " + std::to_string(egl_major) + "." + std::to_string(egl_minor) +
                             " has no desktop OpenGL: " + lastEglError());
  }
  c.gl = eglCreateContext(c.display, config, EGL_NO_CONTEXT, nullptr);
  if (c.gl == EGL_NO_CONTEXT) {
    throw RenderContextError("MujocoRenderer: no OpenGL context from EGL: " + lastEglError());
  }
  if (eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, c.gl) != EGL_TRUE) {
    throw RenderContextError("MujocoRenderer: the OpenGL context cannot be made current without a surface: " +
                             lastEglError());
  }
  checkOpenGl();

  mjv_makeScene(c.model, &c.scene, kMaxSceneGeoms);
  c.scene_made = true;
  mjr_makeContext(c.model, &c.render, mjFONTSCALE_100);
  c.render_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &c.render);
  if (c.render.currentBuffer != mjFB_OFFSCREEN) {
    throw RenderContextError("MujocoRenderer: MuJoCo could not make its offscreen framebuffer");
  }

  c.option.flags[mjVIS_CONTACTPOINT] = 1;
  c.option.flags[mjVIS_CONTACTFORCE] = 1;
  mjv_defaultFreeCamera(c.model, &c.camera);
  c.camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) c.camera.lookat[i] = settings.lookat[static_cast<std::size_t>(i)];
  c.camera.distance = settings.distance;
  c.camera.azimuth = settings.azimuth;
  c.camera.elevation = settings.elevation;

  c.bottom_up.resize(3 * static_cast<std::size_t>(settings.width) * static_cast<std::size_t>(settings.height));
}

MujocoRenderer::~MujocoRenderer() = default;

void MujocoRenderer::render(const mjData* data) {
  Context& c = *context_;
  if (data == nullptr) throw std::invalid_argument("MujocoRenderer::render: no data (null pointer)");
  // mj_copyData ends the process (mju_error) when the buffer sizes differ, as for another model's data.
  if (data->nbuffer != c.data->nbuffer || data->nstack != c.data->nstack) {
    throw std::invalid_argument("MujocoRenderer::render: data of another model (buffer of " +
                                std::to_string(data->nbuffer) + " bytes, expected " +
                                std::to_string(c.data->nbuffer) + ")");
  }
  mj_copyData(c.data, c.model, data);
  if (!c.makeCurrent()) {
    throw std::runtime_error("MujocoRenderer::render: the OpenGL context cannot be made current: " + lastEglError());
  }
  mjv_updateScene(c.model, c.data, &c.option, nullptr, &c.camera, mjCAT_ALL, &c.scene);
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &c.render);
  mjr_render(viewport, &c.scene, &c.render);
  mjr_readPixels(c.bottom_up.data(), nullptr, viewport, &c.render);

  const std::size_t row_bytes = 3 * static_cast<std::size_t>(settings_.width);
  pixels_.resize(c.bottom_up.size());
  for (int row = 0; row < settings_.height; ++row) {
    const std::size_t source = static_cast<std::size_t>(settings_.height - 1 - row) * row_bytes;
    std::memcpy(pixels_.data() + static_cast<std::size_t>(row) * row_bytes, c.bottom_up.data() + source, row_bytes);
  }
}

void MujocoRenderer::writePng(const std::string& path) const {
  if (pixels_.empty()) throw std::runtime_error("MujocoRenderer::writePng(" + path + "): nothing rendered yet");
  ::cfmpc::writePng(path, settings_.width, settings_.height, pixels_.data());
}

}  // namespace cfmpc
