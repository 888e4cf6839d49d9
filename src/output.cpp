#include "output.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

#include "validation_result.hpp"

namespace flotsam {

namespace {
const char* stat_names[] = {"time", "dt", "wall_time", "kinetic_energy", "max_velocity",
                            "ppe_iterations", "ppe_residual", "water_volume"};
constexpr int stat_count = 8;

// An attribute made anew: a resumed run's file has it from the first run (the scene's text may have
// changed its end)
H5::Attribute new_attribute(H5::H5Object& o, const std::string& name, const H5::DataType& type, const H5::DataSpace& space) {
  if (o.attrExists(name)) o.removeAttr(name);
  return o.createAttribute(name, type, space);
}
void string_attribute(H5::H5Object& o, const std::string& name, const std::string& value) {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  new_attribute(o, name, t, H5::DataSpace(H5S_SCALAR)).write(t, value);
}
template <class T>
void scalar_attribute(H5::H5Object& o, const std::string& name, const H5::PredType& type, T value) {
  new_attribute(o, name, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
}
// groups and data sets: a resumed run's file holds them already
template <class Location>
H5::Group group(Location& parent, const std::string& name) {
  return parent.nameExists(name) ? parent.openGroup(name) : parent.createGroup(name);
}

std::string bytes_text(double b) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB"};
  int k = 0;
  while (b >= 1000 && k < 4) b /= 1000, ++k;
  return fmt::format("{:.3g} {}", b, unit[k]);
}

// A failed write (a full disk, the file removed, an I/O error): what failed and how much room is left.
[[noreturn]] void write_failed(const std::string& path, const std::string& detail) {
  std::error_code ec;
  const auto space = std::filesystem::space(std::filesystem::absolute(path).parent_path(), ec);
  throw std::runtime_error(fmt::format("writing the output {} failed ({}){}; the frames written before it are readable",
                                       path, detail, ec ? "" : fmt::format(", {} free on its disk", bytes_text(space.available))));
}
}  // namespace

std::string format_bytes(double bytes) { return bytes_text(bytes); }

void check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error(fmt::format("output {}: the directory {} does not exist", path, dir.string()));
  if (access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error(fmt::format("output {}: cannot write in {} ({})", path, dir.string(), std::strerror(errno)));
  if (fs::is_directory(path, ec)) throw std::runtime_error(fmt::format("output {}: is a directory", path));
}

struct Output::Impl {
  Impl(const std::string& path, bool reopen)
      : file(path, reopen ? H5F_ACC_RDWR : H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, swmr_access(reopen)) {}
  // SWMR needs the latest file format (superblock 3); a reopened file may be a killed run's, its
  // writer's mark still set
  static H5::FileAccPropList swmr_access(bool reopen) {
    H5::FileAccPropList fapl;
    fapl.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    hbool_t clear = true;
    if (reopen && H5Pset(fapl.getId(), "clear_status_flags", &clear) < 0)
      throw std::runtime_error("this HDF5 library cannot clear a file's status flags");
    return fapl;
  }
  H5::H5File file;
  bool writing = false;  // SWMR writing started: no new objects
  H5::DataSet frame_time, frame_offset, frame_count;
  std::vector<std::pair<OutputField, H5::DataSet>> frame_fields;  // the scene's output.fields, in order
  H5::DataSet frame_body;
  bool has_body = false;
  H5::DataSet stats[stat_count];
  hsize_t stat_rows = 0;
  H5::DataSet coupling, coupling_residual, coupling_ppe;
  std::vector<H5::DataSet> probe_time, probe_value;
  hsize_t probe_rows = 0;
  std::vector<std::array<H5::DataSet, 8>> body_sets;  // time, position, orientation, ... per body
  hsize_t body_rows = 0;
  // /validation/<name>: the series, then the scalars written at the end
  struct ValidationSets {
    std::string name;
    H5::DataSet series[5];
    H5::DataSet rms, max, error, peak, passed, points, wall_time, steps, note;
  };
  std::vector<ValidationSets> validation;
};

namespace {
constexpr hsize_t frame_chunk = 16384;  // rows of a frame dataset's chunk

H5::DataSet growing_dataset(H5::Group& g, const char* name, const H5::PredType& type, hsize_t chunk = 4096) {
  if (g.nameExists(name)) return g.openDataSet(name);
  hsize_t dims = 0, maxdims = H5S_UNLIMITED;
  H5::DSetCreatPropList prop;
  prop.setChunk(1, &chunk);
  return g.createDataSet(name, type, H5::DataSpace(1, &dims, &maxdims), prop);
}

template <class T>
void append(H5::DataSet& ds, const std::vector<T>& v, hsize_t start, const H5::PredType& type) {
  const hsize_t rows = v.size(), total = start + rows;
  ds.extend(&total);
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, &rows, &start);
  H5::DataSpace mem(1, &rows);
  ds.write(v.data(), type, mem, file_space);
}
bool is_ppe(int k) { return k == 5 || k == 6; }

H5::DataSet growing_table(H5::Group& g, const char* name, hsize_t columns, hsize_t rows = 1024) {
  if (g.nameExists(name)) return g.openDataSet(name);
  hsize_t dims[2] = {0, columns}, maxdims[2] = {H5S_UNLIMITED, columns}, chunk[2] = {rows, columns};
  H5::DSetCreatPropList prop;
  prop.setChunk(2, chunk);
  return g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims, maxdims), prop);
}

void append_rows(H5::DataSet& ds, const std::vector<double>& v, hsize_t start, hsize_t columns) {
  const hsize_t rows = v.size() / columns;
  hsize_t total[2] = {start + rows, columns}, offset[2] = {start, 0}, count[2] = {rows, columns};
  ds.extend(total);
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
  H5::DataSpace mem(2, count);
  ds.write(v.data(), H5::PredType::NATIVE_DOUBLE, mem, file_space);
}
const char* body_columns[] = {"position", "orientation", "velocity", "angular_velocity", "force", "torque",
                              "contact_force"};

// A scalar written once at the end: its storage made now, so that the write is raw data only (SWMR).
H5::DataSet scalar_dataset(H5::Group& g, const char* name, const H5::DataType& type) {
  if (g.nameExists(name)) return g.openDataSet(name);
  H5::DSetCreatPropList prop;
  prop.setAllocTime(H5D_ALLOC_TIME_EARLY);
  return g.createDataSet(name, type, H5::DataSpace(H5S_SCALAR), prop);
}
constexpr std::size_t note_length = 512;  // bytes of /validation/<name>/note, a fixed-length string
const char* validation_series[] = {"time", "value", "reference_time", "reference_value", "run_value"};
}  // namespace

Output::Output(const std::string& path, const RunAttributes& a, const std::vector<OutputField>& fields, bool reopen)
    : path_(path), dimension_(a.dimension), fields_(fields), pressure_solve_(a.pressure_solve) {
  H5::Exception::dontPrint();
  try {
    impl_ = std::make_unique<Impl>(path, reopen);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot {} the output file ({})", path, reopen ? "reopen" : "create", e.getDetailMsg()));
  }
  auto& f = impl_->file;
  string_attribute(f, "program_version", a.program_version);
  string_attribute(f, "scene", a.scene_text);
  string_attribute(f, "fluid_model", a.fluid_model);
  scalar_attribute(f, "dimension", H5::PredType::NATIVE_INT, a.dimension);
  scalar_attribute(f, "water_density", H5::PredType::NATIVE_DOUBLE, a.water_density);
  scalar_attribute(f, "spacing", H5::PredType::NATIVE_DOUBLE, a.spacing);
  scalar_attribute(f, "smoothing_length", H5::PredType::NATIVE_DOUBLE, a.smoothing_length);
  {
    hsize_t n = a.gravity.size();
    new_attribute(f, "gravity", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n))
        .write(H5::PredType::NATIVE_DOUBLE, a.gravity.data());
  }
  H5::Group stats = group(f, "/stats");
  for (int k = 0; k < stat_count; ++k) {
    if (is_ppe(k) && !pressure_solve_) continue;
    impl_->stats[k] = growing_dataset(stats, stat_names[k], k == 5 ? H5::PredType::NATIVE_INT : H5::PredType::NATIVE_DOUBLE);
  }
  // The frames, one after the other in each dataset: frame k is rows offset[k] .. offset[k] + count[k].
  H5::Group frames = group(f, "/frames");
  impl_->frame_time = growing_dataset(frames, "time", H5::PredType::NATIVE_DOUBLE);
  impl_->frame_offset = growing_dataset(frames, "offset", H5::PredType::NATIVE_UINT64);
  impl_->frame_count = growing_dataset(frames, "count", H5::PredType::NATIVE_UINT64);
  for (OutputField field : fields_) {
    H5::DataSet ds;
    const std::string n = name(field);
    if (field == OutputField::position || field == OutputField::velocity) ds = growing_table(frames, n.c_str(), dimension_, frame_chunk);
    else if (field == OutputField::kind) ds = growing_dataset(frames, "kind", H5::PredType::NATIVE_UINT8, frame_chunk);
    else ds = growing_dataset(frames, n.c_str(), H5::PredType::NATIVE_DOUBLE, frame_chunk);
    impl_->frame_fields.emplace_back(field, ds);
  }
}

void Output::ensure_body_field() {
  if (impl_->has_body) return;
  H5::Group frames = impl_->file.openGroup("/frames");
  impl_->frame_body = growing_dataset(frames, "body", H5::PredType::NATIVE_INT32, frame_chunk);
  impl_->has_body = true;
}

void Output::start_writing() {
  if (impl_->writing) return;
  impl_->file.flush(H5F_SCOPE_GLOBAL);
  if (H5Fstart_swmr_write(impl_->file.getId()) < 0)
    throw std::runtime_error(fmt::format("{}: HDF5 could not start single-writer/multiple-reader writing", path_));
  impl_->writing = true;
}

void unlock_output(const std::string& path) {
  H5::Exception::dontPrint();
  H5::FileAccPropList fapl;
  fapl.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  // HDF5's own h5clear sets this property of the file-access list (HDF5 1.10: H5F_ACS_CLEAR_STATUS_FLAGS_NAME)
  hbool_t clear = true;
  if (H5Pset(fapl.getId(), "clear_status_flags", &clear) < 0)
    throw std::runtime_error("this HDF5 library cannot clear a file's status flags");
  try {
    H5::H5File f(path, H5F_ACC_RDWR, H5::FileCreatPropList::DEFAULT, fapl);
    f.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot open it as an HDF5 file ({})", path, e.getDetailMsg()));
  }
}

void Output::declare_coupling() {
  H5::Group stats = impl_->file.openGroup("/stats");
  impl_->coupling = growing_dataset(stats, "coupling_iterations", H5::PredType::NATIVE_INT);
  impl_->coupling_residual = growing_dataset(stats, "coupling_residual", H5::PredType::NATIVE_DOUBLE);
  impl_->coupling_ppe = growing_dataset(stats, "coupling_ppe_iterations", H5::PredType::NATIVE_INT);
  coupling_ = true;
}

void Output::declare_probes(const std::vector<ProbeAttributes>& probes) {
  if (probes.empty()) return;
  H5::Group all = group(impl_->file, "/probes");
  for (const auto& probe : probes) {
    H5::Group g = group(all, probe.name);
    string_attribute(g, "kind", probe.kind);
    string_attribute(g, "unit", probe.unit);
    impl_->probe_time.push_back(growing_dataset(g, "time", H5::PredType::NATIVE_DOUBLE));
    impl_->probe_value.push_back(probe.width == 1 ? growing_dataset(g, "value", H5::PredType::NATIVE_DOUBLE)
                                                  : growing_table(g, "value", probe.width));
    probe_widths_.push_back(probe.width);
    probe_columns_ += probe.width;
  }
}

void Output::declare_bodies(const std::vector<BodyAttributes>& bodies) {
  if (bodies.empty()) return;
  ensure_body_field();
  H5::Group all = group(impl_->file, "/bodies");
  for (const auto& b : bodies) {
    H5::Group g = group(all, b.name);
    string_attribute(g, "shape", b.shape);
    string_attribute(g, "coupling", b.coupling);
    scalar_attribute(g, "mass", H5::PredType::NATIVE_DOUBLE, b.mass);
    scalar_attribute(g, "volume", H5::PredType::NATIVE_DOUBLE, b.volume);
    hsize_t dims[2] = {3, 3};
    new_attribute(g, "inertia", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims))
        .write(H5::PredType::NATIVE_DOUBLE, b.inertia.data());
    hsize_t three = 3, four = 4;
    new_attribute(g, "shape_origin", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &three))
        .write(H5::PredType::NATIVE_DOUBLE, b.shape_origin.data());
    new_attribute(g, "shape_axes", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &four))
        .write(H5::PredType::NATIVE_DOUBLE, b.shape_axes.data());
    std::array<H5::DataSet, 8> sets;
    sets[0] = growing_dataset(g, "time", H5::PredType::NATIVE_DOUBLE);
    for (int k = 0; k < 7; ++k) sets[k + 1] = growing_table(g, body_columns[k], k == 1 ? 4 : 3);
    impl_->body_sets.push_back(sets);
  }
  bodies_ = bodies.size();
}

void Output::declare_obstacles(const std::vector<std::pair<std::string, std::string>>& name_shape, int first_index) {
  if (name_shape.empty()) return;
  ensure_body_field();
  H5::Group all = group(impl_->file, "/obstacles");
  for (std::size_t k = 0; k < name_shape.size(); ++k) {
    H5::Group g = group(all, name_shape[k].first);
    string_attribute(g, "shape", name_shape[k].second);
    scalar_attribute(g, "body_index", H5::PredType::NATIVE_INT, first_index + static_cast<int>(k));
  }
}

void Output::record_bodies(double time, const std::vector<BodyRow>& rows) {
  pending_body_time_.push_back(time);
  pending_bodies_.insert(pending_bodies_.end(), rows.begin(), rows.end());
}

void Output::record_probes(double time, const std::vector<double>& values) {
  pending_probes_.push_back(time);
  pending_probes_.insert(pending_probes_.end(), values.begin(), values.end());
}

Output::~Output() {
  try {
    flush();
  } catch (...) {
  }
  // Closed here, each in its own try: after a failed write (a full disk) HDF5's own destructors would
  // print a line for every dataset they could not close.
  auto close = [](H5::DataSet& d) {
    try {
      d.close();
    } catch (...) {
    }
  };
  close(impl_->frame_time), close(impl_->frame_offset), close(impl_->frame_count), close(impl_->frame_body);
  for (auto& [name, d] : impl_->frame_fields) close(d);
  for (auto& d : impl_->stats) close(d);
  close(impl_->coupling), close(impl_->coupling_residual), close(impl_->coupling_ppe);
  for (auto& d : impl_->probe_time) close(d);
  for (auto& d : impl_->probe_value) close(d);
  for (auto& sets : impl_->body_sets)
    for (auto& d : sets) close(d);
  for (auto& v : impl_->validation) {
    for (auto& d : v.series) close(d);
    for (H5::DataSet* d : {&v.rms, &v.max, &v.error, &v.peak, &v.passed, &v.points, &v.wall_time, &v.steps, &v.note}) close(*d);
  }
  try {
    impl_->file.close();
  } catch (...) {
  }
}

// The writes' HDF5 errors as messages that say which file failed and how much room its disk has left.
// After one, the file takes nothing more: what it holds stays as it was at its last good flush.
template <class F>
void Output::guarded(F&& write) {
  if (failed_) return;
  try {
    write();
  } catch (const H5::Exception& e) {
    failed_ = true;
    write_failed(path_, e.getDetailMsg());
  } catch (...) {
    failed_ = true;
    throw;
  }
}

Output::Rows Output::rows() const {
  if (!pending_.empty() || !pending_probes_.empty() || !pending_body_time_.empty())
    throw std::logic_error("Output::rows: rows are still pending (flush first)");
  return {frame_times_.size(), frame_rows_, impl_->stat_rows, impl_->probe_rows, impl_->body_rows};
}

Output::Cut Output::resume(const Rows& rows) {
  Cut cut_out;
  guarded([&] {
    const auto length = [](H5::DataSet& ds) {
      hsize_t dims[2] = {0, 0};
      ds.getSpace().getSimpleExtentDims(dims);
      return dims[0];
    };
    if (const hsize_t held = length(impl_->frame_time); held > rows.frames) {
      std::vector<double> t(held);
      impl_->frame_time.read(t.data(), H5::PredType::NATIVE_DOUBLE);
      cut_out.frames = held - rows.frames, cut_out.first_time = t[rows.frames], cut_out.last_time = t.back();
    }
    if (const hsize_t held = length(impl_->stats[0]); held > rows.stats) cut_out.stats = held - rows.stats;
    const auto cut = [&](H5::DataSet& ds, hsize_t n) {
      if (ds.getId() <= 0) return;  // not in this run's file
      H5::DataSpace space = ds.getSpace();
      hsize_t dims[2] = {0, 0};
      const int rank = space.getSimpleExtentDims(dims);
      if (dims[0] < n)
        throw std::runtime_error(fmt::format("{}: it holds {} rows of {} where its checkpoint counted {}: it is not the "
                                             "file the checkpoint was written for",
                                             path_, dims[0], ds.getObjName(), n));
      dims[0] = n;
      if (rank > 0) ds.extend(dims);
    };
    for (auto& ds : impl_->stats) cut(ds, rows.stats);
    if (coupling_) cut(impl_->coupling, rows.stats), cut(impl_->coupling_residual, rows.stats), cut(impl_->coupling_ppe, rows.stats);
    for (auto& ds : impl_->probe_time) cut(ds, rows.probes);
    for (auto& ds : impl_->probe_value) cut(ds, rows.probes);
    for (auto& sets : impl_->body_sets)
      for (auto& ds : sets) cut(ds, rows.bodies);
    cut(impl_->frame_time, rows.frames), cut(impl_->frame_offset, rows.frames), cut(impl_->frame_count, rows.frames);
    for (auto& [name, ds] : impl_->frame_fields) cut(ds, rows.frame_rows);
    if (impl_->has_body) cut(impl_->frame_body, rows.frame_rows);
    for (auto& v : impl_->validation)
      for (auto& ds : v.series) cut(ds, 0);
    impl_->stat_rows = rows.stats, impl_->probe_rows = rows.probes, impl_->body_rows = rows.bodies;
    frame_times_.assign(rows.frames, 0.0);
    std::vector<std::uint64_t> counts(rows.frames);
    if (rows.frames > 0) {
      impl_->frame_time.read(frame_times_.data(), H5::PredType::NATIVE_DOUBLE);
      impl_->frame_count.read(counts.data(), H5::PredType::NATIVE_UINT64);
    }
    frame_sizes_.assign(counts.begin(), counts.end());
    frame_rows_ = rows.frame_rows;
    impl_->file.flush(H5F_SCOPE_GLOBAL);
    write_xdmf();
  });
  return cut_out;
}

void Output::flush() {
  guarded([&] { flush_now(); });
}

template <int Dim>
void Output::write_frame(double time, const Particles<Dim>& p) {
  guarded([&] { write_frame_now(time, p); });
}

void Output::write_validation(const std::vector<ValidationResult>& results, double wall_time, std::size_t steps) {
  guarded([&] { write_validation_now(results, wall_time, steps); });
}

template <int Dim>
void Output::write_frame_now(double time, const Particles<Dim>& p) {
  start_writing();
  const std::size_t n = p.size();
  const hsize_t start = frame_rows_;
  by_id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) by_id_[p.id[i]] = static_cast<std::uint32_t>(i);
  auto vectors = [&](H5::DataSet& ds, const std::vector<Vec<Dim>>& v) {
    buffer_.resize(n * Dim);
    for (std::size_t k = 0; k < n; ++k)
      for (int d = 0; d < Dim; ++d) buffer_[k * Dim + d] = v[by_id_[k]][d];
    append_rows(ds, buffer_, start, Dim);
  };
  auto scalars = [&](H5::DataSet& ds, const std::vector<double>& v) {
    buffer_.resize(n);
    for (std::size_t k = 0; k < n; ++k) buffer_[k] = v[by_id_[k]];
    append(ds, buffer_, start, H5::PredType::NATIVE_DOUBLE);
  };
  for (auto& [field, ds] : impl_->frame_fields) {
    if (field == OutputField::position) vectors(ds, p.position);
    if (field == OutputField::velocity) vectors(ds, p.velocity);
    if (field == OutputField::pressure) scalars(ds, p.pressure);
    if (field == OutputField::density) scalars(ds, p.density);
    if (field == OutputField::kind) {
      std::vector<std::uint8_t> k(n);
      for (std::size_t i = 0; i < n; ++i) k[i] = static_cast<std::uint8_t>(p.kind[by_id_[i]]);
      append(ds, k, start, H5::PredType::NATIVE_UINT8);
    }
  }
  if (impl_->has_body) {  // each particle's body index (obstacles after the bodies), -1 for water and walls
    std::vector<std::int32_t> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = p.owner[by_id_[i]];
    append(impl_->frame_body, b, start, H5::PredType::NATIVE_INT32);
  }
  // The frame's rows, then its offset and count, then (once they are on disk) its time, the record that
  // the frame is whole: a reader of a killed run's file takes the frames that /frames/time lists.
  const hsize_t frame = frame_times_.size();
  append(impl_->frame_offset, std::vector<std::uint64_t>{static_cast<std::uint64_t>(start)}, frame, H5::PredType::NATIVE_UINT64);
  append(impl_->frame_count, std::vector<std::uint64_t>{static_cast<std::uint64_t>(n)}, frame, H5::PredType::NATIVE_UINT64);
  flush_now();
  append(impl_->frame_time, std::vector<double>{time}, frame, H5::PredType::NATIVE_DOUBLE);
  impl_->file.flush(H5F_SCOPE_GLOBAL);
  frame_rows_ += n;
  frame_times_.push_back(time);
  frame_sizes_.push_back(n);
  write_xdmf();
}

void Output::declare_validation(const std::vector<ValidationResult>& entries) {
  if (entries.empty()) return;
  H5::Group all = group(impl_->file, "/validation");
  const H5::StrType note_type(H5::PredType::C_S1, note_length);
  for (const auto& r : entries) {
    H5::Group g = group(all, r.name);
    string_attribute(g, "quantity", r.what);
    string_attribute(g, "unit", r.unit);
    string_attribute(g, "measure", r.measure);
    scalar_attribute(g, "tolerance", H5::PredType::NATIVE_DOUBLE, r.tolerance);
    scalar_attribute(g, "relative", H5::PredType::NATIVE_INT, static_cast<int>(r.relative));
    Impl::ValidationSets v;
    v.name = r.name;
    for (int k = 0; k < 5; ++k) v.series[k] = growing_dataset(g, validation_series[k], H5::PredType::NATIVE_DOUBLE);
    v.rms = scalar_dataset(g, "rms_error", H5::PredType::NATIVE_DOUBLE);
    v.max = scalar_dataset(g, "max_error", H5::PredType::NATIVE_DOUBLE);
    v.error = scalar_dataset(g, "error", H5::PredType::NATIVE_DOUBLE);
    v.peak = scalar_dataset(g, "reference_peak", H5::PredType::NATIVE_DOUBLE);
    v.passed = scalar_dataset(g, "passed", H5::PredType::NATIVE_INT);
    v.points = scalar_dataset(g, "points", H5::PredType::NATIVE_INT);
    v.wall_time = scalar_dataset(g, "wall_time", H5::PredType::NATIVE_DOUBLE);
    v.steps = scalar_dataset(g, "steps", H5::PredType::NATIVE_INT);
    v.note = scalar_dataset(g, "note", note_type);
    impl_->validation.push_back(std::move(v));
  }
}

void Output::write_validation_now(const std::vector<ValidationResult>& results, double wall_time, std::size_t steps) {
  start_writing();
  for (const auto& r : results) {
    auto it = std::find_if(impl_->validation.begin(), impl_->validation.end(),
                           [&](const Impl::ValidationSets& v) { return v.name == r.name; });
    if (it == impl_->validation.end())
      throw std::logic_error(fmt::format("validation entry '{}' was not declared before the run", r.name));
    const std::vector<double>* series[] = {&r.time, &r.value, &r.reference_time, &r.reference_value, &r.run_value};
    for (int k = 0; k < 5; ++k)
      if (!series[k]->empty()) append(it->series[k], *series[k], 0, H5::PredType::NATIVE_DOUBLE);
    const int passed = r.passed, points = static_cast<int>(r.points), step_count = static_cast<int>(steps);
    it->rms.write(&r.rms, H5::PredType::NATIVE_DOUBLE);
    it->max.write(&r.max, H5::PredType::NATIVE_DOUBLE);
    it->error.write(&r.error, H5::PredType::NATIVE_DOUBLE);
    it->peak.write(&r.scale, H5::PredType::NATIVE_DOUBLE);
    it->passed.write(&passed, H5::PredType::NATIVE_INT);
    it->points.write(&points, H5::PredType::NATIVE_INT);
    it->wall_time.write(&wall_time, H5::PredType::NATIVE_DOUBLE);
    it->steps.write(&step_count, H5::PredType::NATIVE_INT);
    std::string note = r.note.substr(0, note_length);
    note.resize(note_length, '\0');
    it->note.write(note.data(), H5::StrType(H5::PredType::C_S1, note_length));
  }
  impl_->file.flush(H5F_SCOPE_GLOBAL);
}

void Output::flush_now() {
  // Each group's `time` is its commit record: appended after the other datasets are on disk, so that a
  // reader of a killed run's file finds at least as many rows in every dataset as `time` has.
  std::vector<double> stat_time, probe_time, body_time;
  const hsize_t stat_start = impl_->stat_rows, probe_start = impl_->probe_rows, body_start = impl_->body_rows;
  if (!pending_.empty()) {
    const hsize_t start = impl_->stat_rows, rows = pending_.size();
    for (int k = 0; k < stat_count; ++k) {
      if (is_ppe(k) && !pressure_solve_) continue;
      if (k == 5) {
        std::vector<int> v(rows);
        for (hsize_t r = 0; r < rows; ++r) v[r] = pending_[r].ppe_iterations;
        append(impl_->stats[k], v, start, H5::PredType::NATIVE_INT);
      } else {
        std::vector<double> v(rows);
        for (hsize_t r = 0; r < rows; ++r) {
          const auto& s = pending_[r];
          const double all[] = {s.time, s.dt, s.wall_time, s.kinetic_energy, s.max_velocity, 0, s.ppe_residual,
                                s.water_volume};
          v[r] = all[k];
        }
        if (k == 0) stat_time = std::move(v);
        else append(impl_->stats[k], v, start, H5::PredType::NATIVE_DOUBLE);
      }
    }
    if (coupling_) {
      std::vector<int> v(rows);
      for (hsize_t r = 0; r < rows; ++r) v[r] = pending_[r].coupling_iterations;
      append(impl_->coupling, v, start, H5::PredType::NATIVE_INT);
      std::vector<double> res(rows);
      for (hsize_t r = 0; r < rows; ++r) res[r] = pending_[r].coupling_residual;
      append(impl_->coupling_residual, res, start, H5::PredType::NATIVE_DOUBLE);
      for (hsize_t r = 0; r < rows; ++r) v[r] = pending_[r].coupling_ppe_iterations;
      append(impl_->coupling_ppe, v, start, H5::PredType::NATIVE_INT);
    }
    impl_->stat_rows = start + rows;
    pending_.clear();
  }
  if (probe_columns_ > 0 && !pending_probes_.empty()) {
    const std::size_t stride = probe_columns_ + 1, rows = pending_probes_.size() / stride;
    std::vector<double> t(rows), v;
    for (std::size_t r = 0; r < rows; ++r) t[r] = pending_probes_[r * stride];
    for (std::size_t q = 0, column = 1; q < probe_widths_.size(); column += probe_widths_[q++]) {
      const std::size_t w = probe_widths_[q];
      v.resize(rows * w);
      for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t k = 0; k < w; ++k) v[r * w + k] = pending_probes_[r * stride + column + k];
      if (w == 1) append(impl_->probe_value[q], v, impl_->probe_rows, H5::PredType::NATIVE_DOUBLE);
      else append_rows(impl_->probe_value[q], v, impl_->probe_rows, w);
    }
    impl_->probe_rows += rows;
    probe_time = std::move(t);
    pending_probes_.clear();
  }
  if (bodies_ > 0 && !pending_body_time_.empty()) {
    const std::size_t steps = pending_body_time_.size();
    for (std::size_t b = 0; b < bodies_; ++b) {
      auto& sets = impl_->body_sets[b];
      for (int k = 0; k < 7; ++k) {
        const hsize_t cols = k == 1 ? 4 : 3;
        std::vector<double> v;
        v.reserve(steps * cols);
        for (std::size_t r = 0; r < steps; ++r) {
          const BodyRow& row = pending_bodies_[r * bodies_ + b];
          const double* src = k == 0   ? row.position.data()
                              : k == 1 ? row.orientation.data()
                              : k == 2 ? row.velocity.data()
                              : k == 3 ? row.angular_velocity.data()
                              : k == 4 ? row.force.data()
                              : k == 5 ? row.torque.data()
                                       : row.contact_force.data();
          v.insert(v.end(), src, src + cols);
        }
        append_rows(sets[k + 1], v, impl_->body_rows, cols);
      }
    }
    impl_->body_rows += steps;
    body_time.swap(pending_body_time_);
    pending_body_time_.clear();
    pending_bodies_.clear();
  }
  impl_->file.flush(H5F_SCOPE_GLOBAL);
  if (stat_time.empty() && probe_time.empty() && body_time.empty()) return;
  if (!stat_time.empty()) append(impl_->stats[0], stat_time, stat_start, H5::PredType::NATIVE_DOUBLE);
  if (!probe_time.empty())
    for (auto& ds : impl_->probe_time) append(ds, probe_time, probe_start, H5::PredType::NATIVE_DOUBLE);
  if (!body_time.empty())
    for (auto& sets : impl_->body_sets) append(sets[0], body_time, body_start, H5::PredType::NATIVE_DOUBLE);
  impl_->file.flush(H5F_SCOPE_GLOBAL);
}

void Output::write_xdmf() const {
  const std::string h5 = std::filesystem::path(path_).filename().string();
  std::filesystem::path xpath(path_);
  xpath.replace_extension(".xdmf");
  const std::string tmp = xpath.string() + ".tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    // each frame's rows of a dataset, as a hyperslab of it: start, stride and count per dimension
    auto slab = [&](const std::string& name, std::size_t first, std::size_t n, int columns, const char* type, int bytes) {
      const std::string dims = columns > 1 ? fmt::format("{} {}", n, columns) : fmt::format("{}", n);
      const std::string all = columns > 1 ? fmt::format("{} {}", frame_rows_, columns) : fmt::format("{}", frame_rows_);
      const std::string select = columns > 1 ? fmt::format("{} 0 1 1 {} {}", first, n, columns)
                                             : fmt::format("{} 1 {}", first, n);
      return fmt::format(
          "<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}\" Type=\"HyperSlab\">"
          "<DataItem Dimensions=\"3 {}\" Format=\"XML\">{}</DataItem>"
          "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/frames/{}</DataItem>"
          "</DataItem>",
          dims, columns > 1 ? 2 : 1, select, all, type, bytes, h5, name);
    };
    std::size_t first = 0;
    for (std::size_t f = 0; f < frame_times_.size(); ++f) {
      const std::size_t n = frame_sizes_[f];  // water that spills out of the tank leaves later frames
      x << fmt::format("<Grid Name=\"frame{:06d}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n", f, frame_times_[f]);
      x << fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
      x << fmt::format("<Geometry GeometryType=\"{}\">{}</Geometry>\n", dimension_ == 2 ? "XY" : "XYZ",
                       slab("position", first, n, dimension_, "Float", 8));
      for (OutputField field : fields_) {
        if (field == OutputField::position) continue;
        const std::string name = flotsam::name(field);
        const bool vec = field == OutputField::velocity;
        const bool kind = field == OutputField::kind;
        x << fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}</Attribute>\n", name,
                         vec ? "Vector" : "Scalar", slab(name, first, n, vec ? dimension_ : 1, kind ? "UChar" : "Float", kind ? 1 : 8));
      }
      x << "</Grid>\n";
      first += n;
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    x.close();
    if (!x) {  // a full disk: keep the last whole sidecar
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      write_failed(xpath.string(), "the XDMF sidecar could not be written");
    }
  }
  std::filesystem::rename(tmp, xpath);
}

template void Output::write_frame<2>(double, const Particles<2>&);
template void Output::write_frame<3>(double, const Particles<3>&);

}  // namespace flotsam
