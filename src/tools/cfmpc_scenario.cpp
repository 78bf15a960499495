// cfmpc_scenario FILE [--no-contact-feedback] [--plant ENGINE] [--out DIR] [--set KEY=VALUE]...
// Runs a scenario file in closed loop on its plant (makePlant: the built-in simulator or MuJoCo),
// writes log.csv, summary.json and plots into DIR (default ./out/<scenario name>, with _no_feedback
// and _mujoco appended as they apply), and prints the summary. Exit code 1 with the error on bad input.

#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <iostream>
#include <string>
#include <vector>

#include "cfmpc/model/urdf.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_plant.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"
#ifdef CFMPC_HAVE_MUJOCO_RENDER
#include "cfmpc/mujoco/frame_recorder.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "cfmpc/mujoco/mujoco_renderer.hpp"
#endif

namespace {

int usage(const char* program) {
  std::cerr << "usage: " << program << " FILE [--no-contact-feedback] [--plant ENGINE] [--out DIR] [--no-plots] [--set KEY=VALUE]...\n"
            << "  --no-contact-feedback  the OCP ignores contacts (the paper's comparison)\n"
            << "  --plant ENGINE         builtin or mujoco: the file's plant.engine for this run\n"
            << "  --render               MuJoCo plant: PNG frames (25 per simulated second) in DIR/frames, and DIR/<name>.mp4\n"
            << "                         where ffmpeg is installed (uncompressed PNG: about 0.9 MB a frame)\n"
            << "  --render-fps N         frames per simulated second instead of 25 (implies --render)\n"
            << "  --out DIR              where log.csv, summary.json and the plots go (default ./out/<name>)\n"
            << "  --no-plots             skip gnuplot\n"
            << "  --set KEY=VALUE        override a value of the file by its dotted key, e.g. obstacles.0.center.x=0.45\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, out, engine;
  std::vector<std::string> overrides;
  bool feedback = true, plots = true, render = false;
  double render_fps = 25.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-contact-feedback") feedback = false;
    else if (arg == "--no-plots") plots = false;
    else if (arg == "--render") render = true;
    else if (arg == "--render-fps" && i + 1 < argc) {
      render = true;
      try {
        render_fps = std::stod(argv[++i]);
      } catch (const std::exception&) {
        render_fps = 0.0;
      }
      if (!(render_fps > 0.0 && render_fps <= 1000.0)) {
        std::cerr << "error: --render-fps " << argv[i] << ": expected a number of frames per second in (0, 1000]\n";
        return usage(argv[0]);
      }
    }
    else if (arg == "--out" && i + 1 < argc) out = argv[++i];
    else if (arg == "--plant" && i + 1 < argc) engine = argv[++i];
    else if (arg == "--set" && i + 1 < argc) overrides.emplace_back(argv[++i]);
    else if (arg == "-h" || arg == "--help") return usage(argv[0]), 0;
    else if (!arg.empty() && arg[0] != '-' && file.empty()) file = arg;
    else {
      std::cerr << "error: unexpected argument '" << arg << "'\n";
      return usage(argv[0]);
    }
  }
  if (file.empty()) return usage(argv[0]);
  try {
    if (!feedback) overrides.emplace_back("controller.use_contact_feedback=false");
    if (!engine.empty()) overrides.emplace_back("plant.engine=" + engine);
    const cfmpc::Scenario loaded = cfmpc::loadScenario(file, overrides);
    cfmpc::RunOptions options;
    const bool mujoco = loaded.plant_engine == cfmpc::PlantEngine::Mujoco;
    options.output_directory =
        out.empty() ? "out/" + loaded.name + (feedback ? "" : "_no_feedback") + (mujoco ? "_mujoco" : "") : out;
    options.plots = plots;
    options.progress = &std::cerr;
    const cfmpc::Model model = cfmpc::loadUrdf(loaded.model_path);
    // The load-data determination first, where the file asks for one: on a plant of its own.
    const cfmpc::Scenario scenario = cfmpc::calibrateScenario(loaded, model);
    const std::unique_ptr<cfmpc::Plant> plant = cfmpc::makePlant(scenario, model);
    cfmpc::ScenarioSummary summary;
    if (render) {
#ifdef CFMPC_HAVE_MUJOCO_RENDER
      const auto* mujoco = dynamic_cast<const cfmpc::MujocoPlant*>(plant.get());
      if (!mujoco) throw std::invalid_argument("--render draws the MuJoCo plant: add --plant mujoco");
      // The arm and what it touches, from the front and the side the hand comes from, a little above.
      cfmpc::RenderSettings view;
      view.width = 960;
      view.height = 720;
      view.lookat = {0.3, 0.0, 0.45};
      view.distance = 1.4;
      view.azimuth = 220.0;
      view.elevation = -15.0;
      cfmpc::MujocoRenderer renderer(mujoco->mujocoModel(), view);
      cfmpc::FrameRecorder recorder(renderer, options.output_directory + "/frames", render_fps, &std::cerr);
      options.observer = [&](const cfmpc::PeriodRecord&) { recorder.record(mujoco->last().time, mujoco->mujocoData()); };
      summary = cfmpc::runScenario(scenario, *plant, options);
      recorder.finish(options.output_directory + "/" + scenario.name + ".mp4");
      std::cout << "wrote " << recorder.frameCount() << " frames to " << recorder.directory() << "\n";
#else
      throw std::invalid_argument("--render: this cfmpc_scenario was built without MuJoCo's renderer (MuJoCo and EGL)");
#endif
    } else {
      summary = cfmpc::runScenario(scenario, *plant, options);
    }
    std::cout << cfmpc::toText(summary) << "wrote " << options.output_directory << "/{log.csv, summary.json"
              << (plots ? ", *.png" : "") << "}\n";
    return summary.plant_failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
