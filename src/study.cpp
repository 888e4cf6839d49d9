#include "study.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "checked_yaml.hpp"
#include "scene.hpp"
#include "svg_plot.hpp"

extern char** environ;

namespace flotsam {

using namespace checked_yaml;

std::vector<std::vector<std::string>> Study::combinations() const {
  std::vector<std::vector<std::string>> out{fixed};
  for (const auto& [key, values] : grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& base : out)
      for (const auto& v : values) {
        auto c = base;
        c.push_back(key + "=" + v);
        next.push_back(std::move(c));
      }
    out = std::move(next);
  }
  return out;
}

Study load_study(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(fmt::format("{}: cannot open the study file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const Context c{path, {}};
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::ParserException& e) {
    throw SceneError(fmt::format("{}:{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) throw SceneError(path + ": the study file is empty");
  Study s;
  s.file = path;
  Map top(c, root, "");
  s.name = text(top, "name", std::filesystem::path(path).stem().string());
  s.scene = text(top, "scene", "");
  if (s.scene.empty()) top.missing("scene", "the scene file, relative to the study");
  std::filesystem::path where(s.scene);
  if (where.is_relative()) where = std::filesystem::path(path).parent_path() / where;
  s.scene = where.lexically_normal().string();
  if (!std::filesystem::exists(s.scene)) fail(c, top.node()["scene"], "scene", "no such file: " + s.scene);
  // the grid: scene keys and their values, every combination run
  if (!top.has("grid")) top.missing("grid", "a mapping of scene keys to lists of values");
  const YAML::Node grid = top["grid"];
  if (!grid.IsMap() || grid.size() == 0)
    fail(c, grid, "grid", "expected a mapping of scene keys to lists of values, got " + show(grid));
  for (const auto& kv : grid) {
    const std::string key = kv.first.as<std::string>();
    const std::string p = "grid." + key;
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      fail(c, kv.second, p, "expected a list of values, got " + show(kv.second));
    std::vector<std::string> values;
    for (std::size_t i = 0; i < kv.second.size(); ++i) {
      if (!kv.second[i].IsScalar()) fail(c, kv.second[i], fmt::format("{}[{}]", p, i), "expected a value, got " + show(kv.second[i]));
      values.push_back(kv.second[i].Scalar());
    }
    s.grid.emplace_back(key, values);
  }
  if (top.has("set")) {
    const YAML::Node set = top["set"];
    if (!set.IsMap()) fail(c, set, "set", "expected a mapping of scene keys to values, got " + show(set));
    for (const auto& kv : set) {
      if (!kv.second.IsScalar()) fail(c, kv.second, "set." + kv.first.as<std::string>(), "expected a value, got " + show(kv.second));
      s.fixed.push_back(kv.first.as<std::string>() + "=" + kv.second.Scalar());
    }
  } else {
    top["set"];
  }
  s.threads = integer(top, "threads", "the OpenMP threads of each run", 1, 1024, 1);
  s.parallel = integer(top, "parallel", "the runs at once (0: the cores over threads)", 0, 1024, 0);
  s.output = text(top, "output", s.name);
  if (top.has("errors")) {
    const YAML::Node e = top["errors"];
    if (!e.IsSequence()) fail(c, e, "errors", "expected a list of the scene's validation entries, got " + show(e));
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (!e[i].IsScalar()) fail(c, e[i], fmt::format("errors[{}]", i), "expected an entry's name, got " + show(e[i]));
      s.errors.push_back(e[i].Scalar());
    }
  } else {
    top["errors"];
  }
  top.finish();
  // every combination's scene loads: a bad value is refused now, not after hours of runs
  const auto combos = s.combinations();
  for (const auto& overrides : combos) {
    try {
      const Scene scene = load_scene(s.scene, overrides);
      if (!top.has("errors"))
        for (const auto& v : scene.validation)
          if (std::find(s.errors.begin(), s.errors.end(), v.name) == s.errors.end()) s.errors.push_back(v.name);
      for (std::size_t i = 0; i < s.errors.size(); ++i)
        if (std::none_of(scene.validation.begin(), scene.validation.end(),
                         [&](const ValidationSpec& v) { return v.name == s.errors[i]; }))
          fail(c, top.node()["errors"][i], fmt::format("errors[{}]", i),
               fmt::format("the scene {} has no validation entry '{}'", s.scene, s.errors[i]));
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      // point at the grid key or the set key whose value the scene refused
      YAML::Node at = top.node();
      std::string key = "study";
      for (const auto& [k, values] : s.grid)
        if (msg.find("--set " + k + ":") != std::string::npos) at = grid[k], key = "grid." + k;
      if (top.has("set"))
        for (const auto& kv : top.node()["set"])
          if (msg.find("--set " + kv.first.as<std::string>() + ":") != std::string::npos)
            at = kv.second, key = "set." + kv.first.as<std::string>();
      if (msg.starts_with(path + ":")) throw;  // already the study's own error
      fail(c, at, key, fmt::format("the scene refuses the combination {}: {}", fmt::join(overrides, " "), msg));
    }
  }
  return s;
}

namespace {

struct RunRecord {
  std::vector<std::string> overrides;
  std::string output, log;
  int status = -1;  // the exit status; -1: killed by a signal
  double wall = 0;  // s, the whole process
  long peak_kb = 0;
  std::size_t steps = 0;
  std::vector<double> rms, max;  // per reported entry; NaN: not written
  std::vector<int> passed;
};

double read_double(const H5::Group& g, const char* name) {
  double v = std::nan("");
  g.openDataSet(name).read(&v, H5::PredType::NATIVE_DOUBLE);
  return v;
}

void read_results(RunRecord& r, const std::vector<std::string>& errors) {
  r.rms.assign(errors.size(), std::nan(""));
  r.max.assign(errors.size(), std::nan(""));
  r.passed.assign(errors.size(), 0);
  H5::Exception::dontPrint();
  try {
    H5::H5File f(r.output, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);  // also the file of a run that was killed
    hsize_t n = 0;
    f.openDataSet("/stats/time").getSpace().getSimpleExtentDims(&n);
    r.steps = n;
    for (std::size_t k = 0; k < errors.size(); ++k) {
      if (!f.nameExists("/validation") || !f.openGroup("/validation").nameExists(errors[k])) continue;
      const H5::Group g = f.openGroup("/validation/" + errors[k]);
      r.rms[k] = read_double(g, "rms_error");
      r.max[k] = read_double(g, "max_error");
      int p = 0;
      g.openDataSet("passed").read(&p, H5::PredType::NATIVE_INT);
      r.passed[k] = p;
    }
  } catch (const H5::Exception&) {
    // a run that stopped before writing: its row says so by its status
  }
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string value_of(const std::string& override_kv) { return override_kv.substr(override_kv.find('=') + 1); }

// The children's environment: this one's, with threads that sleep when idle, as the benchmarks time.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) env.emplace_back(*e);
  if (!std::getenv("OMP_WAIT_POLICY")) env.emplace_back("OMP_WAIT_POLICY=passive");
  return env;
}

// Starts one run of the study, its output and log in the study's directory.
pid_t spawn_run(const std::string& program, const Study& study, const RunRecord& r, std::vector<char*>& envp) {
  std::vector<std::string> args{program, "run", study.scene, "--threads", std::to_string(study.threads), "-o", r.output,
                                "--overwrite"};  // the study's own directory: a study run again replaces its runs
  for (const auto& o : r.overrides) args.insert(args.end(), {"--set", o});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(fmt::format("cannot start {}: {}", program, std::strerror(rc)));
  return pid;
}

void print_finished(const RunRecord& r, std::size_t k, std::size_t count, const Study& study) {
  fmt::print("  run {:3d}/{} {:<48} {:8.1f} s  {}\n", k + 1, count,
             fmt::format("{}", fmt::join(r.overrides.begin() + static_cast<std::ptrdiff_t>(study.fixed.size()),
                                         r.overrides.end(), " ")),
             r.wall,
             r.status == 0   ? "ok"
             : r.status == 4 ? "finished, a validation entry failed"
             : r.status < 0  ? "killed by a signal"
                             : fmt::format("stopped (exit status {}; {})", r.status, r.log));
}

// Runs every combination, `parallel` at once.
std::vector<RunRecord> run_all(const Study& study, const std::vector<std::vector<std::string>>& combos,
                               const std::string& program, int parallel) {
  namespace fs = std::filesystem;
  std::vector<std::string> env = child_environment();
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<RunRecord> runs(combos.size());
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::size_t next = 0, done = 0;
  while (done < runs.size()) {
    while (next < runs.size() && static_cast<int>(running.size()) < parallel) {
      RunRecord& r = runs[next];
      r.overrides = combos[next];
      r.output = (fs::path(study.output) / fmt::format("run_{:03d}.h5", next + 1)).string();
      r.log = (fs::path(study.output) / fmt::format("run_{:03d}.log", next + 1)).string();
      running[spawn_run(program, study, r, envp)] = {next, std::chrono::steady_clock::now()};
      ++next;
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) throw std::runtime_error(fmt::format("waiting for the study's runs: {}", std::strerror(errno)));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    RunRecord& r = runs[it->second.first];
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.peak_kb = usage.ru_maxrss;
    read_results(r, study.errors);
    ++done;
    print_finished(r, it->second.first, runs.size(), study);
    running.erase(it);
  }
  return runs;
}

// The study's table, as CSV and as markdown (printed too).
void write_tables(const Study& study, const std::vector<RunRecord>& runs, int parallel) {
  namespace fs = std::filesystem;
  // the table: CSV and markdown
  const fs::path dir(study.output);
  std::ofstream csv(dir / "study.csv");
  csv << "run";
  for (const auto& [key, values] : study.grid) csv << "," << csv_cell(key);
  csv << ",status,wall_s,steps,peak_memory_mb";
  for (const auto& e : study.errors) csv << "," << csv_cell(e + "_rms") << "," << csv_cell(e + "_max") << "," << csv_cell(e + "_passed");
  csv << "\n";
  std::ostringstream md;
  md << "| run |";
  for (const auto& [key, values] : study.grid) md << " `" << key << "` |";
  md << " status | wall (s) | steps | peak memory (MB) |";
  for (const auto& e : study.errors) md << " " << e << " rms | " << e << " max |";
  md << "\n|";
  const std::size_t columns = 5 + study.grid.size() + 2 * study.errors.size();
  for (std::size_t k = 0; k < columns; ++k) md << "---|";
  md << "\n";
  auto status_text = [](int s) {
    return s == 0 ? std::string("ok") : s == 4 ? std::string("entry failed") : s < 0 ? std::string("killed") : fmt::format("stopped ({})", s);
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunRecord& r = runs[k];
    csv << k + 1;
    md << "| " << k + 1 << " |";
    for (std::size_t g = 0; g < study.grid.size(); ++g) {
      const std::string v = value_of(r.overrides[study.fixed.size() + g]);
      csv << "," << csv_cell(v);
      md << " " << v << " |";
    }
    csv << "," << r.status << "," << fmt::format("{:.3f}", r.wall) << "," << r.steps << ","
        << fmt::format("{:.1f}", r.peak_kb / 1024.0);
    md << " " << status_text(r.status) << " | " << fmt::format("{:.1f}", r.wall) << " | " << r.steps << " | "
       << fmt::format("{:.0f}", r.peak_kb / 1024.0) << " |";
    for (std::size_t e = 0; e < study.errors.size(); ++e) {
      csv << "," << fmt::format("{:.6g}", r.rms[e]) << "," << fmt::format("{:.6g}", r.max[e]) << "," << r.passed[e];
      md << " " << (std::isnan(r.rms[e]) ? std::string("—") : fmt::format("{:.3g}", r.rms[e])) << (r.passed[e] ? "" : " ✗")
         << " | " << (std::isnan(r.max[e]) ? std::string("—") : fmt::format("{:.3g}", r.max[e])) << " |";
    }
    csv << "\n";
    md << "\n";
  }
  std::ofstream(dir / "study.md") << "# Study " << study.name << "\n\n`flotsam study " << study.file << "`: "
                                  << runs.size() << " runs of `" << study.scene << "`, " << study.threads
                                  << " thread(s) each, " << parallel
                                  << " at once; errors relative to the reference's peak unless the entry says "
                                     "otherwise; ✗: the entry failed its tolerance.\n\n"
                                  << md.str();
  fmt::print("\n{}", md.str());
}

// A plot per entry: the RMS error against the wall time, the Pareto front marked.
void write_plots(const Study& study, const std::vector<RunRecord>& runs) {
  namespace fs = std::filesystem;
  const fs::path dir(study.output);
  for (std::size_t e = 0; e < study.errors.size(); ++e) {
    std::vector<PlotPoint> points;
    for (std::size_t k = 0; k < runs.size(); ++k) points.push_back({runs[k].wall, runs[k].rms[e], std::to_string(k + 1)});
    mark_pareto_front(points);
    write_loglog_svg((dir / (study.errors[e] + ".svg")).string(),
                     fmt::format("{}: {} against run time", study.name, study.errors[e]), "wall time of the run (s)",
                     "RMS error", points);
  }
}

}  // namespace

int run_study(const Study& study, const std::string& program) {
  namespace fs = std::filesystem;
  fs::create_directories(study.output);
  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  const int parallel = study.parallel > 0 ? study.parallel : static_cast<int>(std::max(1L, cores / study.threads));
  const auto combos = study.combinations();
  fmt::print("study {}: {} runs of {} ({} at once, {} thread{} each) -> {}/\n", study.name, combos.size(), study.scene,
             parallel, study.threads, study.threads > 1 ? "s" : "", study.output);
  const std::vector<RunRecord> runs = run_all(study, combos, program, parallel);
  write_tables(study, runs, parallel);
  write_plots(study, runs);
  const fs::path dir(study.output);
  fmt::print("\nwrote {}, {}{}\n", (dir / "study.csv").string(), (dir / "study.md").string(),
             study.errors.empty() ? "" : fmt::format(" and {} plot{}", study.errors.size(), study.errors.size() > 1 ? "s" : ""));
  const bool all_ok = std::all_of(runs.begin(), runs.end(), [](const RunRecord& r) { return r.status == 0; });
  return all_ok ? 0 : 4;
}

}  // namespace flotsam
