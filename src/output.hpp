// One HDF5 file per run (layout in docs/output.md) and its XDMF sidecar for ParaView.
// Frames are written in particle-id order, so a particle keeps its row from frame to frame.
// Crash safety: the file is HDF5's single-writer/multiple-reader (SWMR) format. Every group, dataset
// and attribute is made before the first frame; from then on datasets only grow and take values, and
// HDF5 orders its writes so that the file on disk is whole at every moment. A run killed at any point
// leaves a file that opens with SWMR reading (h5py: swmr=True), holding every frame flushed before it;
// `flotsam unlock` clears the writer's mark so that any reader opens it (the kill tests: docs/reliability.md).
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "output_field.hpp"
#include "particles.hpp"

namespace flotsam {

struct ValidationResult;

struct StepStatistics {
  double time, dt, wall_time, kinetic_energy, max_velocity, water_volume;
  int ppe_iterations;
  double ppe_residual;
  int coupling_iterations;  // sub-iterations of the strong body coupling (0 without)
  double coupling_residual;  // its last residual (m/s^2)
  int coupling_ppe_iterations;  // CG iterations of all the step's pressure solves (0 without)
};

struct RunAttributes {
  std::string program_version, scene_text, fluid_model;
  int dimension;
  double water_density, spacing, smoothing_length;
  std::vector<double> gravity;
  bool pressure_solve = true;  // ISPH: the statistics' pressure-solve columns are written
};

class Output {
 public:
  // reopen: a run resumed from its checkpoint goes on in its file; the declare_* calls then open what
  // they would make, and resume() cuts the file back to the checkpoint's rows.
  Output(const std::string& path, const RunAttributes& attributes, const std::vector<OutputField>& fields,
         bool reopen = false);
  ~Output();

  template <int Dim>
  void write_frame(double time, const Particles<Dim>& p);
  void record(const StepStatistics& s) { pending_.push_back(s); }
  // Probes: one group /probes/<name> with `time` and `value`, a row per sample; `value` is 1-D for a
  // scalar probe (width 1) and T x width for a vector one (a force: width 3).
  struct ProbeAttributes {
    std::string name, kind, unit;
    std::size_t width = 1;
  };
  void declare_probes(const std::vector<ProbeAttributes>& probes);
  // Adds /stats/coupling_iterations, coupling_residual and coupling_ppe_iterations (runs with strongly coupled bodies); call
  // before the first record.
  void declare_coupling();
  void record_probes(double time, const std::vector<double>& values);  // every probe's columns, in order
  // Bodies: /bodies/<name> with time, position, orientation (w, x, y, z), velocity, angular_velocity,
  // force, torque, contact_force, one row per step; attributes as given.
  struct BodyAttributes {
    std::string name, shape, coupling;
    double mass, volume;
    std::array<double, 9> inertia;  // about the centre of mass, body frame, row-major
    // the body frame in the shape's own frame (a mesh file's): x_file = origin + axes * x_body
    std::array<double, 3> shape_origin;
    std::array<double, 4> shape_axes;  // quaternion w, x, y, z
  };
  struct BodyRow {
    std::array<double, 3> position, velocity, angular_velocity, force, torque, contact_force;
    std::array<double, 4> orientation;
  };
  void declare_bodies(const std::vector<BodyAttributes>& bodies);
  // Obstacles: /obstacles/<name> with attributes `shape` and `body_index`, the index their particles
  // carry in the frames' `body` dataset (after the bodies'); no datasets (their forces are probes).
  void declare_obstacles(const std::vector<std::pair<std::string, std::string>>& name_shape, int first_index);
  // /validation/<name> for each entry (name, what, unit, measure, relative and tolerance as given);
  // write_validation fills them in at the end.
  void declare_validation(const std::vector<ValidationResult>& entries);
  void record_bodies(double time, const std::vector<BodyRow>& rows);
  // /validation/<name>: the run's samples (time, value), the compared points (reference_time,
  // reference_value, run_value) and the errors as attributes, with the run's wall time and steps.
  void write_validation(const std::vector<ValidationResult>& results, double wall_time, std::size_t steps);
  // The file takes no new object after this; write_frame starts it if it has not been.
  void start_writing();
  void flush();  // statistics rows, then the HDF5 buffers to disk
  // The rows the file holds of each kind, after a flush: a checkpoint's record of the output.
  struct Rows {
    std::uint64_t frames = 0, frame_rows = 0, stats = 0, probes = 0, bodies = 0;
  };
  Rows rows() const;
  // After the declarations of a reopened file: every dataset cut back to `rows` (the validation's
  // series, written at the end, to none), so that the resumed run appends where the checkpoint was.
  // Returns what was cut: the frames and statistics rows written after the checkpoint, which the
  // resumed run writes again.
  struct Cut {
    std::uint64_t frames = 0, stats = 0;
    double first_time = 0, last_time = 0;  // of the frames cut
  };
  Cut resume(const Rows& rows);
  std::size_t frames() const { return frame_times_.size(); }
  double last_frame_time() const { return frame_times_.empty() ? -1.0 : frame_times_.back(); }
  bool failed() const { return failed_; }  // a write failed (a full disk): the file holds what it held before
  const std::string& path() const { return path_; }

 private:
  void write_xdmf() const;
  void ensure_body_field();
  void flush_now();
  template <class F>
  void guarded(F&& write);
  bool failed_ = false;  // a write failed: nothing more is written
  template <int Dim>
  void write_frame_now(double time, const Particles<Dim>& p);
  void write_validation_now(const std::vector<ValidationResult>& results, double wall_time, std::size_t steps);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int dimension_;
  std::vector<OutputField> fields_;
  std::vector<double> frame_times_;
  std::vector<std::size_t> frame_sizes_;  // particles per frame
  std::size_t frame_rows_ = 0;            // rows of the frames' datasets, all frames
  std::vector<StepStatistics> pending_;
  std::vector<double> pending_probes_;  // rows of (time, every probe's columns)
  std::vector<std::size_t> probe_widths_;
  std::size_t probe_columns_ = 0;
  std::vector<double> pending_body_time_;
  std::vector<BodyRow> pending_bodies_;  // rows of all bodies, step by step
  std::size_t bodies_ = 0;
  bool pressure_solve_ = true;
  bool coupling_ = false;  // the ppe_* statistics exist only for a model that solves for pressure
  std::vector<std::uint32_t> by_id_;  // scratch: row of each id
  std::vector<double> buffer_;
};

// Before a run: the output's directory exists and can be written in; throws a message saying what is wrong.
void check_output_path(const std::string& path);
std::string format_bytes(double bytes);  // "3.1 GB"

// Clears the mark HDF5 leaves in a file whose writer was killed ("file is already open for write"), so
// that any reader opens it; the file's contents are not touched. Throws if it is not an HDF5 file.
void unlock_output(const std::string& path);

}  // namespace flotsam
