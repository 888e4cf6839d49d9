// The message of the SceneError that loading a scene text raises, or "" when it loads: for the tests of
// file:line:key errors.
#pragma once
#include <string>
#include <vector>

#include "scene.hpp"

namespace flotsam::testing {

inline std::string scene_error(const std::string& text, const std::string& name,
                               const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(text, name, overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace flotsam::testing
