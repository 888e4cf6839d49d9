// What a run will take, reckoned from its scene's numbers before anything large is built: its particles
// of each kind, its peak memory and the least its output will hold. `flotsam check` prints it; `run`
// refuses a scene that does not fit the machine's memory (docs/reliability.md: how each is reckoned).
#pragma once
#include <cstddef>

#include "scene.hpp"

namespace flotsam {

struct RunSize {
  double water = 0, wall = 0, body = 0;  // particles (water: its boxes' lattice sites, overlaps counted twice)
  double memory = 0;                     // bytes at the run's peak
  double output = 0;                     // bytes the output and its checkpoints hold at the least
  double particles() const { return water + wall + body; }
};

RunSize estimate_run_size(const Scene& s);

// What a run writes at the least, for this many particles and bodies: its frames, a statistics, body and
// probe row a step, and two checkpoints (one and the next as it is written).
double least_output_bytes(const Scene& s, double particles, std::size_t bodies);
double least_frames(const Scene& s);

// The memory this process may still take (bytes): the kernel's MemAvailable, or the control group's
// limit less its use where that is less. Infinity where neither can be read.
double available_memory();

// Throws a SceneError (at fluid.spacing) if the estimate exceeds the available memory, with both figures
// and the spacing that would fit.
void require_memory(const Scene& s, const RunSize& size, double available);

}  // namespace flotsam
