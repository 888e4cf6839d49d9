// The flotsam program: `flotsam run SCENE`, `flotsam check SCENE`, `flotsam study STUDY` and `flotsam unlock FILE`.
#include <CLI/CLI.hpp>
#include <H5Cpp.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "body_inputs.hpp"
#include "checkpoint.hpp"
#include "output_claim.hpp"
#include "run_size.hpp"
#include "scene.hpp"
#include "simulation.hpp"
#include "stop_request.hpp"
#include "study.hpp"
#include "version.hpp"

using namespace flotsam;

namespace {

template <int Dim>
void print_plan(const Simulation<Dim>& sim) {
  const auto& p = sim.particles();
  const auto& scene_size = sim.scene().tank.size;
  bool rounded = false;
  for (int d = 0; d < Dim; ++d) rounded = rounded || std::abs(sim.tank_size()[d] - scene_size[d]) > 1e-9 * scene_size[d];
  if (rounded)
    fmt::print("tank: [{:.6g}] m, the scene's [{:.6g}] m rounded to whole spacings of {:.6g} m\n",
               fmt::join(sim.tank_size().data(), sim.tank_size().data() + Dim, ", "), fmt::join(scene_size, ", "),
               sim.scene().fluid.spacing);
  if (const std::string plan = sim.fluid().plan(); !plan.empty()) fmt::print("{}\n", plan);
  fmt::print("particles: {} water, {} wall, {} body (shells and obstacles), {} solid (koshizuka-oka), {} rigid (bodies "
             "solved in the projection) ({} in all); h = {:.6g} m\n",
             p.count(ParticleKind::water), p.count(ParticleKind::wall), p.count(ParticleKind::boundary),
             p.count(ParticleKind::solid), p.count(ParticleKind::rigid), p.size(), sim.smoothing_length());
  if (const auto* b = sim.bodies()) {
    for (const auto& body : b->bodies()) {
      if (body.input.obstacle) {
        fmt::print("obstacle {}: {} particles, volume {:.6g} m^3, fixed (a static Bullet shape)\n", body.input.name,
                   body.particles, body.volume);
        continue;
      }
      fmt::print("body {}: {} particles, mass {:.6g} kg, volume {:.6g} m^3, inertia [{:.4g}, {:.4g}, {:.4g}] kg m^2, {}",
                 body.input.name, body.particles, body.mass, body.volume, body.inertia[0], body.inertia[1],
                 body.inertia[2], name(body.input.coupling));
      if (body.coupling == BodyCoupling::passive_solid) fmt::print(" (filled, particles of density {:.6g} kg/m^3)", body.solid_density);
      else if (body.coupling == BodyCoupling::projected) fmt::print(" (filled, solved in the projection as fluid of density {:.6g} kg/m^3)", body.solid_density);
      else if (body.coupling == BodyCoupling::strong_shell) fmt::print(" (a shell of boundary particles, strongly coupled)");
      else fmt::print(" (a shell of boundary particles, its force handed over once a step)");
      fmt::print("\n");
    }
    fmt::print("Bullet world: {}\n", b->has_bullet() ? "the tank's walls, the obstacles and the bullet bodies"
                                                     : "none (every body is koshizuka-oka)");
  }
  fmt::print("stages, each step:\n");
  for (const auto& s : sim.stages()) fmt::print("  {:<28} {}\n", s.name, s.what);
}

// The estimate, before anything large is built (run_size.hpp)
void print_size(const RunSize& r) {
  fmt::print("size (estimated before building): about {:.0f} water, {:.0f} wall and {:.0f} body particles; peak memory "
             "about {}; the output at least {}\n",
             r.water, r.wall, r.body, format_bytes(r.memory), format_bytes(r.output));
}

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{:02d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}

// The validation entries' errors beside the run's wall time; true if any failed.
bool print_validation(const std::vector<ValidationResult>& results, double wall) {
  auto show = [](const ValidationResult& r, double e) {
    return r.relative ? fmt::format("{:.3g} %", 100 * e) : fmt::format("{:.4g} {}", e, r.unit);
  };
  fmt::print("validation ({} entr{}, run wall time {:.2f} s):\n", results.size(), results.size() > 1 ? "ies" : "y", wall);
  bool failed = false;
  for (const auto& r : results) {
    fmt::print("  {:<20} {}: rms {}, max {} over {} points; ", r.name, r.what, show(r, r.rms), show(r, r.max),
               r.points);
    if (!r.note.empty()) fmt::print("FAILED: {}\n", r.note);
    else fmt::print("{} error {} {}: {}\n", r.measure, r.passed ? "within" : "above", show(r, r.tolerance),
                    r.passed ? "passed" : "FAILED");
    failed = failed || !r.passed;
  }
  return failed;
}

// Before the run: the output can be made, and its disk has room for what the run will write at the least.
template <int Dim>
void check_output_room(const Simulation<Dim>& sim, const std::string& out_path) {
  check_output_path(out_path);
  std::error_code ec;
  const auto space = std::filesystem::space(std::filesystem::absolute(out_path).parent_path(), ec);
  const double need = least_output_bytes(sim.scene(), static_cast<double>(sim.particles().size()),
                                         sim.bodies() ? sim.scene().bodies.size() : 0);
  if (!ec && need > static_cast<double>(space.available))
    throw std::runtime_error(fmt::format(
        "output {}: the run will write at least {} ({:.0f} frames of {} particles, the statistics and two checkpoints) and its disk has "
        "{} free; write fewer frames (output.every), fewer output.fields, or elsewhere (-o)",
        out_path, format_bytes(need), least_frames(sim.scene()),
        sim.particles().size(), format_bytes(static_cast<double>(space.available))));
}

// What `flotsam run` was given: to print the command that resumes it
struct RunCommand {
  std::string scene_path;
  std::vector<std::string> sets;
  bool energy_budget = false;
  bool resume = false;
};

// Peak resident memory per particle, and what the fluid model's parts hold of it at the end (their buffers
// are kept from step to step, so about what they held at the peak); the rest is the program, its
// libraries, the bodies and the output's buffers.
template <int Dim>
void print_memory(const Simulation<Dim>& sim) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak = 1024.0 * static_cast<double>(usage.ru_maxrss), n = std::max<double>(1.0, sim.particles().size());
  fmt::print("memory: peak {} resident, {:.0f} bytes per particle; per particle:", format_bytes(peak), peak / n);
  double held = 0;
  for (const MemoryShare& m : sim.fluid().memory()) {
    fmt::print(" {} {:.0f},", m.holder, m.bytes / n);
    held += static_cast<double>(m.bytes);
  }
  fmt::print(" the rest {:.0f} (program, libraries, bodies, output)\n", std::max(0.0, peak - held) / n);
}

template <int Dim>
int report(const Simulation<Dim>& sim, const Scene& scene, Output& out, bool energy_budget, int status) {
  const auto& p = sim.particles();
  const double wall = sim.wall_time();
  fmt::print("summary: {} steps to t = {:.6g} s in {:.2f} s wall ({} threads); {:.3g} particle-steps/s; {} frames -> {}\n",
             sim.steps(), sim.time(), wall, omp_get_max_threads(), p.size() * sim.steps() / std::max(wall, 1e-9),
             out.frames(), out.path());
  print_memory(sim);
  if (sim.spilled() > 0)
    fmt::print("spilled: {} water particles ({:.3g} kg) left the tank over its walls' top, the first at t = {:.6g} s; "
               "the run went on without them\n",
               sim.spilled(), sim.spilled() * p.mass * (Dim == 2 ? sim.scene().depth : 1.0), sim.first_spill());
  if (const auto& w = sim.through_walls(); w.most > 0)
    fmt::print("through walls: water was found more than a spacing behind a wall's surface, {} particles at most at "
               "once; the first, particle {}, at t = {:.6g} s behind the {} wall (docs/stability.md)\n",
               w.most, w.first_particle, w.first_time, w.first_wall);
  if (sim.collisions() > 0)
    fmt::print("collisions: water particles came nearer than half a spacing {} times (pair-steps), the first at "
               "t = {:.6g} s, and were parted (docs/methods.md)\n",
               sim.collisions(), sim.first_collision());
  if (sim.kept_out() > 0)
    fmt::print("inside bodies: water was found past a body's first particles {} times (particle-steps), the first at "
               "t = {:.6g} s, and put back to their depth (docs/methods.md)\n",
               sim.kept_out(), sim.first_kept_out());
  if (const double gain = sim.energy_gain(); !std::isnan(gain))
    fmt::print("energy: the water's and bodies' mechanical energy rose at most {:.3g} % above its start (of what they "
               "held above the floor; a run stops at {:.3g} %)\n",
               100 * gain, 100 * scene.health.energy_gain);
  if (const auto* b = sim.bodies(); b && b->has_bullet())
    fmt::print("contacts: the bodies' contacts did {:+.4g} J of work over the run{}\n", b->contact_work(),
               Dim == 2 ? " (of the depth)" : "");
  if (const auto& c = sim.coupling_shortfall(); c.steps > 0)
    fmt::print("strong coupling: {} of {} steps reached coupling_iterations ({}) above the tolerance and went on with "
               "their best iterate; the largest residual {:.3g} m/s^2, body '{}' at t = {:.6g} s (/stats/coupling_residual)\n",
               c.steps, sim.steps(), sim.scene().coupling_iterations, c.worst, c.body, c.at);
  if (const auto* f = sim.isph(); f && f->coarse_fallbacks() > 0)
    fmt::print("pressure solves: the two-level preconditioner's coarse matrix was not positive definite in {} of {} "
               "solves; they ran with the Jacobi preconditioner and converged\n",
               f->coarse_fallbacks(), f->solves());
  if (!sim.validation().empty()) {
    const auto results = sim.validation().results();
    if (!out.failed()) out.write_validation(results, wall, sim.steps());
    if (print_validation(results, wall) && status == 0) status = 4;
  }
  double staged = 0;
  for (const auto& s : sim.stages()) staged += s.seconds;
  for (const auto& s : sim.stages())
    fmt::print("  {:<28} {:9.3f} s  {:5.1f} %\n", s.name, s.seconds, 100 * s.seconds / std::max(staged, 1e-12));
  if (energy_budget) {
    fmt::print("energy budget of the water (J{}), change over each stage, summed over the run:\n",
               Dim == 2 ? " per metre of depth" : "");
    double k = 0, u = 0;
    for (const auto& s : sim.stages()) {
      if (std::abs(s.kinetic) < 1e-9 && std::abs(s.potential) < 1e-9) continue;  // reordering round-off
      fmt::print("  {:<28} kinetic {:+12.5g}   potential {:+12.5g}\n", s.name, s.kinetic, s.potential);
      k += s.kinetic, u += s.potential;
    }
    fmt::print("  {:<28} kinetic {:+12.5g}   potential {:+12.5g}   total {:+.5g}\n", "all", k, u, k + u);
  }
  return status;
}


// The command that resumes a run from its checkpoint, as this one was started
std::string resume_command(const RunCommand& c, const std::string& out_path) {
  std::string cmd = fmt::format("flotsam run {} --resume {}", c.scene_path, out_path);
  for (const auto& s : c.sets) cmd += fmt::format(" --set '{}'", s);
  return cmd;
}

template <int Dim>
int run(const Scene& scene, const std::string& out_path, const RunCommand& command) {
  const bool resuming = command.resume;
  Simulation<Dim> sim(scene);
  sim.measure_energy(command.energy_budget);
  const std::string checkpoint_file = checkpoint_path(out_path);
  const double every = scene.output.checkpoint_every;
  double next_checkpoint = every, last_checkpoint_time = -1;
  Output::Rows rows;
  if (resuming) {
    const StateArchive a = read_checkpoint(checkpoint_file);
    if (const auto changes = scene_changes(a, scene); !changes.empty())
      throw std::runtime_error(fmt::format(
          "cannot resume {} from its checkpoint {}: the scene differs from the one the run was started with, in what "
          "changes its path (only {} may change):\n  {}",
          out_path, checkpoint_file, changeable_keys(), fmt::join(changes, "\n  ")));
    sim.restore(a);
    const auto& r = a.integers("output/rows");
    rows = {static_cast<std::uint64_t>(r.at(0)), static_cast<std::uint64_t>(r.at(1)), static_cast<std::uint64_t>(r.at(2)),
            static_cast<std::uint64_t>(r.at(3)), static_cast<std::uint64_t>(r.at(4))};
    next_checkpoint = a.real("checkpoint/next");
    last_checkpoint_time = sim.time();
    if (sim.time() >= scene.time.end - 1e-12)
      throw std::runtime_error(fmt::format("cannot resume {}: its checkpoint is at t = {:.6g} s, the scene's end "
                                           "(time.end); give a later time.end to go on",
                                           out_path, sim.time()));
  } else {
    check_output_room(sim, out_path);
  }
  print_plan(sim);
  RunAttributes attr{FLOTSAM_VERSION, to_yaml(scene), name(scene.fluid.model), Dim, scene.fluid.density,
                     scene.fluid.spacing, sim.smoothing_length(), scene.gravity, scene.fluid.model == FluidModel::isph};
  Output out(out_path, attr, scene.output.fields, resuming);
  sim.declare_output(out);
  if (resuming) {
    const Output::Cut cut = out.resume(rows);
    fmt::print("resumed from {} at step {}, t = {:.6g} s; {} frames kept\n", checkpoint_file, sim.steps(), sim.time(),
               out.frames());
    if (cut.frames > 0 || cut.stats > 0)
      fmt::print("  cut from {}, written after the checkpoint and to be written again: {} frames (t = {:.6g} to "
                 "{:.6g} s), {} statistics rows\n",
                 out_path, cut.frames, cut.first_time, cut.last_time, cut.stats);
  }
  const bool tty = isatty(fileno(stderr));
  auto progress = [&](const RunProgress& r) {
    if (!tty) return;
    const double rate = r.steps / std::max(r.wall, 1e-9);
    const double eta = r.time > 0 ? r.wall * (r.end - r.time) / r.time : -1;
    fmt::print(stderr, "\r  t = {:.4f} / {:.4g} s   step {}   {:.1f} steps/s   ETA {}   ", r.time, r.end, r.steps,
               rate, clock_text(eta));
  };
  // Checkpoints: every `every` simulated seconds (their times part of the run's state, so that a resumed
  // run writes them where the uninterrupted one does), or wall-clock seconds since the last one.
  std::size_t checkpoints = 0;
  double checkpoint_seconds = 0, last_checkpoint_wall = omp_get_wtime();
  const auto due = [&] {
    if (!(every > 0)) return false;
    if (scene.output.checkpoint_wall) return omp_get_wtime() - last_checkpoint_wall >= every;
    return sim.time() >= next_checkpoint - 1e-9 * every;
  };
  const auto write = [&] {
    const double t0 = omp_get_wtime();
    out.flush();
    StateArchive a;
    sim.save(a);
    put_scene(a, scene);
    const Output::Rows r = out.rows();
    a.put_integers("output/rows", std::vector<std::uint64_t>{r.frames, r.frame_rows, r.stats, r.probes, r.bodies});
    if (!scene.output.checkpoint_wall && every > 0)
      while (next_checkpoint <= sim.time() + 1e-9 * every) next_checkpoint += every;
    a.put("checkpoint/next", next_checkpoint);
    write_checkpoint(checkpoint_file, a);
    last_checkpoint_time = sim.time();
    ++checkpoints;
    last_checkpoint_wall = omp_get_wtime();
    checkpoint_seconds += last_checkpoint_wall - t0;
    sim.add_wall_time(last_checkpoint_wall - t0);
  };
  int status = 0;
  try {
    for (;;) {
      sim.run(&out, progress, {}, due);
      if (sim.stopped_by() != 0 || sim.time() >= scene.time.end - 1e-12) break;
      write();  // run() paused for it
    }
    if (sim.stopped_by() != 0) {
      write();
      sim.write_stop_frame(out);
    }
  } catch (const std::exception& e) {
    if (tty) fmt::print(stderr, "\n");
    fmt::print(stderr, "flotsam: run stopped: {}\n  the output {} holds {} frames up to the last good step\n", e.what(),
               out.path(), out.frames());
    if (last_checkpoint_time >= 0)
      fmt::print(stderr, "  its last checkpoint, at t = {:.6g} s, is {} (resume: {})\n", last_checkpoint_time,
                 checkpoint_file, resume_command(command, out_path));
    status = 3;
  }
  if (tty && status == 0) fmt::print(stderr, "\n");
  if (const int signal = sim.stopped_by(); signal != 0 && status == 0) {
    fmt::print(stderr, "flotsam: stopped by {} after step {} (t = {:.6g} s of {:.6g} s); the output {} is closed with {} frames, the last at "
               "t = {:.6g} s; the checkpoint {} holds the run's state there. Resume it with:\n  {}\n",
               signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : fmt::format("signal {}", signal), sim.steps(),
               sim.time(), scene.time.end, out.path(), out.frames(), out.last_frame_time(), checkpoint_file,
               resume_command(command, out_path));
    status = 128 + signal;
  }
  if (checkpoints > 0)
    fmt::print("checkpoints: {} written to {}, {:.3g} s in all\n", checkpoints, checkpoint_file, checkpoint_seconds);
  return report(sim, scene, out, command.energy_budget, status);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flotsam: incompressible SPH water and rigid bodies"};
  app.set_version_flag("--version", FLOTSAM_VERSION);
  app.require_subcommand(1);
  std::string scene_path, out_path;
  std::vector<std::string> sets;
  int threads = 0;
  auto add_common = [&](CLI::App* c) {
    c->add_option("scene", scene_path, "scene file (YAML)")->required();
    c->add_option("--set", sets, "override a scene value, e.g. --set fluid.spacing=0.005")->take_all();
  };
  CLI::App* run_cmd = app.add_subcommand("run", "run a scene");
  add_common(run_cmd);
  run_cmd->add_option("-o,--output", out_path, "output HDF5 file (default: the scene's output.file)");
  run_cmd->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096).description("a whole number from 1"));
  bool energy_budget = false;
  run_cmd->add_flag("--energy-budget", energy_budget,
                    "print each stage's change of the water's kinetic and potential energy at the end");
  bool overwrite = false;
  run_cmd->add_flag("--overwrite", overwrite,
                    "replace an existing output of an earlier run (and remove its checkpoint); a file that is not a "
                    "flotsam output is never replaced");
  std::string resume_path;
  run_cmd->add_option("--resume", resume_path,
                      "go on with this run's output from its last checkpoint (RUN.checkpoint.h5 beside it), "
                      "appending to it (docs/reliability.md)")
      ->check(CLI::ExistingFile);
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scene and print it resolved, with its stages");
  add_common(check_cmd);
  CLI::App* study_cmd = app.add_subcommand("study", "run a scene over a grid of overrides and tabulate error against run time");
  std::string study_path;
  study_cmd->add_option("study", study_path, "study file (YAML; docs/studies.md)")->required();
  bool study_check = false;
  study_cmd->add_flag("--check", study_check, "check the study and every combination's scene, run nothing");
  CLI::App* unlock_cmd = app.add_subcommand(
      "unlock", "clear the mark a killed run leaves in its HDF5 file, so that any reader opens it (docs/output.md)");
  std::string unlock_path;
  unlock_cmd->add_option("file", unlock_path, "the run's HDF5 file")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) omp_set_num_threads(threads);
  if (threads > omp_get_num_procs())  // more threads than cores share them, and every loop waits for the slowest
    fmt::print(stderr, "flotsam: warning: --threads {} is more than the {} cores this process may use; the run will be "
                       "slower than with {}\n", threads, omp_get_num_procs(), omp_get_num_procs());

  try {
    if (unlock_cmd->parsed()) {
      const OutputLock lock(unlock_path);  // a live run's file must keep its writer's mark
      unlock_output(unlock_path);
      fmt::print("{}: unlocked\n", unlock_path);
      return 0;
    }
    if (study_cmd->parsed()) {
      const Study study = load_study(study_path);
      if (!study_check) return run_study(study, std::filesystem::read_symlink("/proc/self/exe").string());
      fmt::print("# {}: valid; {} runs of {}, reporting {}\n", study_path, study.combinations().size(), study.scene,
                 study.errors.empty() ? std::string("no validation entry") : fmt::format("{}", fmt::join(study.errors, ", ")));
      return 0;
    }
    const Scene scene = load_scene(scene_path, sets);
    for (const auto& w : scene.warnings) fmt::print(stderr, "flotsam: warning: {}\n", w);
    with_dimension(scene.dimension, [&]<int Dim>() {
      require_no_overlaps<Dim>(scene);
      return 0;
    });
    const RunSize size = estimate_run_size(scene);
    if (check_cmd->parsed()) {
      fmt::print("# {}: valid\n{}", scene_path, to_yaml(scene));
      print_size(size);
      try {
        require_memory(scene, size, available_memory());
      } catch (const SceneError& e) {
        fmt::print(stderr, "flotsam: warning: {}\n  `flotsam run` refuses it on this machine; the scene is not built here\n", e.what());
        return 0;
      }
      with_dimension(scene.dimension, [&]<int Dim>() {
        Simulation<Dim> sim(scene);
        print_plan(sim);
        return 0;
      });
      return 0;
    }
    if (!resume_path.empty()) {
      if (!out_path.empty() && std::filesystem::absolute(out_path) != std::filesystem::absolute(resume_path))
        throw std::runtime_error(fmt::format("--resume {} goes on in that file; -o {} names another", resume_path, out_path));
      out_path = resume_path;
    }
    if (out_path.empty()) out_path = scene.output.file;
    if (!resume_path.empty() && overwrite) throw std::runtime_error("--resume goes on with a run's output; --overwrite replaces it: give one");
    check_output_path(out_path);
    const OutputLock lock(out_path);  // held to the end: the output, its checkpoint and sidecar are this run's
    if (resume_path.empty()) claim_new_output(out_path, overwrite);
    require_memory(scene, size, available_memory());
    install_stop_handlers();
    const RunCommand command{scene_path, sets, energy_budget, !resume_path.empty()};
    return with_dimension(scene.dimension, [&]<int Dim>() { return run<Dim>(scene, out_path, command); });
  } catch (const SceneError& e) {
    fmt::print(stderr, "flotsam: {}\n", e.what());
    return 2;
  } catch (const H5::Exception& e) {  // the output's own errors are messages; this is the last resort
    fmt::print(stderr, "flotsam: HDF5 error in {}: {}\n", e.getFuncName(), e.getDetailMsg());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "flotsam: {}\n", e.what());
    return 1;
  }
}
