// libFuzzer target for the scene loader (tools/fuzz.sh builds and runs it; docs/reliability.md).
// Any bytes are a scene file. The loader must either accept them or refuse them with a SceneError,
// which names the file, line and key. A crash, a hang, a sanitizer report, or any other exception is a
// finding. A scene it accepts must also survive its own resolved form (to_yaml, then load again) and the
// checks before a run is built: its size reckoned, its solids checked for overlaps.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "body_inputs.hpp"
#include "run_size.hpp"
#include "scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  flotsam::Scene scene;
  try {
    scene = flotsam::load_scene_text(text, "fuzz.yaml");
  } catch (const flotsam::SceneError&) {
    return 0;  // refused, with file:line: as it should
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene loader: an error without file and line: %s\n", e.what());
    std::abort();
  }
  try {
    const flotsam::RunSize size = flotsam::estimate_run_size(scene);
    if (!(size.memory >= 0)) {
      std::fprintf(stderr, "run size: a memory estimate of %g bytes\n", size.memory);
      std::abort();
    }
    if (scene.dimension == 2) flotsam::require_no_overlaps<2>(scene);
    else flotsam::require_no_overlaps<3>(scene);
  } catch (const flotsam::SceneError&) {
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "geometry checks: an error without file and line: %s\n", e.what());
    std::abort();
  }
  try {
    flotsam::load_scene_text(flotsam::to_yaml(scene), "resolved.yaml");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene loader: the resolved scene does not load again: %s\n", e.what());
    std::abort();
  }
  return 0;
}
