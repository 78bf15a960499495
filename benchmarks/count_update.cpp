// Runs the MPC protocol of cfmpc_bench_mpc (tests/support/mpc_protocol.hpp) deterministically, for
// scripts/count-instructions.sh: records one episode of 300 updates in closed loop, then replays
// updates 1..299 through a fresh Controller primed with update 0 (the episode's cold start), each
// inside countedUpdate(), the one function callgrind collects (--toggle-collect). Prints the number
// of counted updates, by which the script divides the collected instruction count.
//
// Usage: cfmpc_count_update CONTACTS [MAX_ITERATIONS] [path/to/lwr4plus.urdf]
//   CONTACTS 0, 1 or 2; MAX_ITERATIONS 1 (default, one Box-FDDP iteration) or e.g. 10 (converged)

#include <cstdio>
#include <string>

#include "model_path.hpp"
#include "support/mpc_protocol.hpp"

namespace {

// Kept out of line so that callgrind sees it as a function to toggle collection on.
[[gnu::noinline]] const cfmpc::Command& countedUpdate(cfmpc::Controller& controller, const cfmpc::bench::RecordedUpdate& in) {
  return controller.update(in.time, in.state, in.feedback);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s CONTACTS [MAX_ITERATIONS] [path/to/lwr4plus.urdf]\n", argv[0]);
    return 2;
  }
  const int contacts = std::stoi(argv[1]);
  const int iterations = argc > 2 ? std::stoi(argv[2]) : 1;
  if (contacts < 0 || contacts > 2 || iterations < 1) {
    std::fprintf(stderr, "CONTACTS must be 0, 1 or 2 and MAX_ITERATIONS >= 1\n");
    return 2;
  }
  const std::string urdf = argc > 3 ? argv[3] : cfmpc::bench::defaultUrdfPath();
  const cfmpc::bench::Recording recording =
      cfmpc::bench::recordEpisode(urdf, contacts, cfmpc::bench::protocolSettings(iterations));
  cfmpc::Controller controller(recording.model, recording.settings, recording.references);
  const auto& updates = recording.updates;
  controller.update(updates[0].time, updates[0].state, updates[0].feedback);
  double solver_iterations = 0.0;
  for (size_t k = 1; k < updates.size(); ++k) {
    const cfmpc::Command& command = countedUpdate(controller, updates[k]);
    if (command.status != cfmpc::ControllerStatus::Ok || command.torque != updates[k].torque)
      cfmpc::bench::die("update " + std::to_string(k) + " did not replay the recorded closed loop");
    solver_iterations += command.iterations;
  }
  const auto counted = static_cast<double>(updates.size() - 1);
  std::printf("counted_updates %zu\nmean_solver_iterations %.3f\n", updates.size() - 1, solver_iterations / counted);
  return 0;
}
