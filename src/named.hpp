// A value a scene key chooses among, with its name in scene files. Each choice's enum has a table
// `names(E)`; the loader reads a name and to_yaml writes it back by that table, so that the engine sees
// the value, never the name.
#pragma once
#include <stdexcept>
#include <string>

namespace flotsam {

template <class E>
struct Named {
  E value;
  const char* name;
};

// The scene file's name of a chosen value.
template <class E>
std::string name(E value) {
  for (const auto& n : names(value))
    if (n.value == value) return n.name;
  throw std::logic_error("a scene value without a name");
}

}  // namespace flotsam
