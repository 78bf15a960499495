// Bytes → loadUrdfFromString. Any text either becomes a Model that the dynamics can run on, or is
// refused with std::invalid_argument whose message starts with "URDF <source>: " (urdf.hpp). A crash,
// undefined behaviour, a leak or any other exception is a bug.
//
// Except one leak that is urdfdom's: when it rejects a file whose joints form a loop, parseURDF
// drops a link tree that owns itself (urdfdom 3.0.1; cfmpc cannot reach it to break the cycle). Files
// urdfdom rejects are therefore loaded with leak detection off; on every file it accepts, a leak is
// cfmpc's and is reported.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#if defined(__SANITIZE_ADDRESS__)
#define CFMPC_FUZZ_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CFMPC_FUZZ_LSAN 1
#endif
#endif
#ifdef CFMPC_FUZZ_LSAN
#include <sanitizer/lsan_interface.h>
#endif

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "invariant.hpp"

namespace {

const std::string kSource = "fuzz.urdf";

// Default options, then the chain cut at the last frame and rooted at the first moving link: root
// and tip choose the path through the tree, a part of the loader the default options never reach.
void load(const std::string& xml, const cfmpc::UrdfOptions& options, bool try_cuts) {
  using cfmpc::fuzz::require;
  try {
    const cfmpc::Model model = cfmpc::loadUrdfFromString(xml, options, kSource);
    require(model.nq() >= 1 && model.nv() == model.nq(), "a loaded model has at least one joint");
    cfmpc::Data data(model);
    cfmpc::gravityTorque(model, data, Eigen::VectorXd::Zero(model.nq()));
    if (try_cuts) {
      load(xml, cfmpc::UrdfOptions{"", model.frames().back().name}, false);
      load(xml, cfmpc::UrdfOptions{model.link(1).name, ""}, false);
    }
  } catch (const std::invalid_argument& e) {
    require(std::string(e.what()).rfind("URDF " + kSource + ": ", 0) == 0,
            std::string("the message names the source: ") + e.what());
  } catch (const std::exception& e) {
    cfmpc::fuzz::violated(std::string("an exception other than std::invalid_argument: ") + e.what());
  } catch (...) {
    cfmpc::fuzz::violated("a non-standard exception");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(bytes), size);
#ifdef CFMPC_FUZZ_LSAN
  __lsan_disable();
  console_bridge::noOutputHandler();
  const bool urdfdom_accepts = urdf::parseURDF(xml) != nullptr;
  console_bridge::restorePreviousOutputHandler();
  if (urdfdom_accepts) __lsan_enable();
  load(xml, {}, true);
  if (!urdfdom_accepts) __lsan_enable();
#else
  load(xml, {}, true);
#endif
  return 0;
}
