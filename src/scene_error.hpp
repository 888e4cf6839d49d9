// An error in a scene or study file: its message starts with file:line:column (or "--set key") and
// names the key. Thrown by the loaders; main prints it and exits with status 2.
#pragma once
#include <stdexcept>

namespace flotsam {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace flotsam
