// What the run's containers hold, for its memory report (docs/performance.md, "Where the bytes go"):
// the bytes of their elements, by holder. What a vector reserved beyond its size has not been written,
// so it is not resident and not counted.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace flotsam {

// The bytes of the given vectors' elements.
template <class... V>
std::size_t held_bytes(const V&... v) {
  return (std::size_t{0} + ... + (v.size() * sizeof(typename V::value_type)));
}

// One holder's bytes, named as the memory report prints it.
struct MemoryShare {
  std::string holder;
  std::size_t bytes = 0;
};
using MemoryReport = std::vector<MemoryShare>;

}  // namespace flotsam
