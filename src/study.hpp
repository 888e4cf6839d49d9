// `flotsam study STUDY.yaml`: one scene run over every combination of a grid of overrides, each run a
// `flotsam run` of its own (several at once where the cores allow), and what each cost and how far it
// was off gathered: wall time, steps, peak memory and the scene's validation errors, into a CSV, a
// markdown table and, per validation entry, a log-log plot of error against wall time with the Pareto
// front (the runs no other run beats in both) marked. docs/studies.md has the keys.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace flotsam {

struct Study {
  std::string file;        // where it was read from
  std::string name;
  std::string scene;       // the scene file, resolved against the study's directory
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;  // a scene key and its values, in order
  std::vector<std::string> fixed;   // "key=value" overrides of every run
  std::vector<std::string> errors;  // the scene's validation entries reported (all of them by default)
  int threads = 1;                  // OpenMP threads of each run
  int parallel = 0;                 // runs at once; 0: the cores over `threads`
  std::string output;               // the directory of the runs and the results

  // Every combination's overrides (fixed ones first), the grid's first key varying slowest.
  std::vector<std::vector<std::string>> combinations() const;
};

// Reads and checks a study: its keys, and every combination's scene (loaded, not run), so that a bad
// value is refused before hours of runs. Errors are SceneErrors naming the study file's line.
Study load_study(const std::string& path);

// Runs every combination with `program` (this executable), writes <output>/study.csv, study.md and
// <entry>.svg, prints the table; returns 0 when every run finished and every reported entry passed.
int run_study(const Study& study, const std::string& program);

}  // namespace flotsam
