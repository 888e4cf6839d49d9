#include "output.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "validation.hpp"

namespace flotsam {

namespace {
const char* stat_names[] = {"time", "dt", "wall_time", "kinetic_energy", "max_velocity",
                            "ppe_iterations", "ppe_residual", "water_volume"};
constexpr int stat_count = 8;

void string_attribute(H5::H5Object& o, const std::string& name, const std::string& value) {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR)).write(t, value);
}
template <class T>
void scalar_attribute(H5::H5Object& o, const std::string& name, const H5::PredType& type, T value) {
  o.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
}
}  // namespace

struct Output::Impl {
  explicit Impl(const std::string& path) : file(path, H5F_ACC_TRUNC), frames(file.createGroup("/frames")) {}
  H5::H5File file;
  H5::Group frames;
  H5::DataSet stats[stat_count];
  hsize_t stat_rows = 0;
  H5::DataSet coupling, coupling_residual, coupling_ppe;
  std::vector<H5::DataSet> probe_time, probe_value;
  hsize_t probe_rows = 0;
  std::vector<std::array<H5::DataSet, 8>> body_sets;  // time, position, orientation, ... per body
  hsize_t body_rows = 0;
};

namespace {
H5::DataSet growing_dataset(H5::Group& g, const char* name, const H5::PredType& type) {
  hsize_t dims = 0, maxdims = H5S_UNLIMITED, chunk = 4096;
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

H5::DataSet growing_table(H5::Group& g, const char* name, hsize_t columns) {
  hsize_t dims[2] = {0, columns}, maxdims[2] = {H5S_UNLIMITED, columns}, chunk[2] = {1024, columns};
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
}  // namespace

Output::Output(const std::string& path, const RunAttributes& a, const std::vector<std::string>& fields)
    : path_(path), dimension_(a.dimension), fields_(fields), pressure_solve_(a.fluid_model != "wcsph") {
  H5::Exception::dontPrint();
  try {
    impl_ = std::make_unique<Impl>(path);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot create the output file ({})", path, e.getDetailMsg()));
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
    f.createAttribute("gravity", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n))
        .write(H5::PredType::NATIVE_DOUBLE, a.gravity.data());
  }
  H5::Group stats = f.createGroup("/stats");
  for (int k = 0; k < stat_count; ++k) {
    if (is_ppe(k) && !pressure_solve_) continue;
    impl_->stats[k] = growing_dataset(stats, stat_names[k], k == 5 ? H5::PredType::NATIVE_INT : H5::PredType::NATIVE_DOUBLE);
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
  H5::Group group = impl_->file.createGroup("/probes");
  for (const auto& probe : probes) {
    H5::Group g = group.createGroup(probe.name);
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
  H5::Group group = impl_->file.createGroup("/bodies");
  for (const auto& b : bodies) {
    H5::Group g = group.createGroup(b.name);
    string_attribute(g, "shape", b.shape);
    string_attribute(g, "coupling", b.coupling);
    scalar_attribute(g, "mass", H5::PredType::NATIVE_DOUBLE, b.mass);
    scalar_attribute(g, "volume", H5::PredType::NATIVE_DOUBLE, b.volume);
    hsize_t dims[2] = {3, 3};
    g.createAttribute("inertia", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims))
        .write(H5::PredType::NATIVE_DOUBLE, b.inertia.data());
    hsize_t three = 3, four = 4;
    g.createAttribute("shape_origin", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &three))
        .write(H5::PredType::NATIVE_DOUBLE, b.shape_origin.data());
    g.createAttribute("shape_axes", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &four))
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
  H5::Group group = impl_->file.createGroup("/obstacles");
  for (std::size_t k = 0; k < name_shape.size(); ++k) {
    H5::Group g = group.createGroup(name_shape[k].first);
    string_attribute(g, "shape", name_shape[k].second);
    scalar_attribute(g, "body_index", H5::PredType::NATIVE_INT, first_index + static_cast<int>(k));
  }
  obstacles_ = name_shape.size();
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
}

template <int Dim>
void Output::write_frame(double time, const Particles<Dim>& p) {
  const std::size_t n = p.size();
  by_id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) by_id_[p.id[i]] = static_cast<std::uint32_t>(i);
  H5::Group g = impl_->frames.createGroup(fmt::format("{:06d}", frame_times_.size()));
  scalar_attribute(g, "time", H5::PredType::NATIVE_DOUBLE, time);
  auto write_vectors = [&](const char* name, const std::vector<Vec<Dim>>& v) {
    buffer_.resize(n * Dim);
    for (std::size_t k = 0; k < n; ++k)
      for (int d = 0; d < Dim; ++d) buffer_[k * Dim + d] = v[by_id_[k]][d];
    hsize_t dims[2] = {n, Dim};
    g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims))
        .write(buffer_.data(), H5::PredType::NATIVE_DOUBLE);
  };
  auto write_scalars = [&](const char* name, const std::vector<double>& v) {
    buffer_.resize(n);
    for (std::size_t k = 0; k < n; ++k) buffer_[k] = v[by_id_[k]];
    hsize_t dims = n;
    g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &dims))
        .write(buffer_.data(), H5::PredType::NATIVE_DOUBLE);
  };
  for (const auto& f : fields_) {
    if (f == "position") write_vectors("position", p.position);
    if (f == "velocity") write_vectors("velocity", p.velocity);
    if (f == "pressure") write_scalars("pressure", p.pressure);
    if (f == "density") write_scalars("density", p.density);
    if (f == "kind") {
      std::vector<std::uint8_t> k(n);
      for (std::size_t i = 0; i < n; ++i) k[i] = static_cast<std::uint8_t>(p.kind[by_id_[i]]);
      hsize_t dims = n;
      g.createDataSet("kind", H5::PredType::NATIVE_UINT8, H5::DataSpace(1, &dims))
          .write(k.data(), H5::PredType::NATIVE_UINT8);
    }
  }
  if (bodies_ + obstacles_ > 0) {  // each particle's body index (obstacles after the bodies), -1 for water and walls
    std::vector<std::int32_t> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = p.body[by_id_[i]];
    hsize_t dims = n;
    g.createDataSet("body", H5::PredType::NATIVE_INT32, H5::DataSpace(1, &dims)).write(b.data(), H5::PredType::NATIVE_INT32);
  }
  frame_times_.push_back(time);
  frame_sizes_.push_back(n);
  flush();
  write_xdmf();
}

void Output::write_validation(const std::vector<ValidationResult>& results, double wall_time, std::size_t steps) {
  if (results.empty()) return;
  H5::Group group = impl_->file.createGroup("/validation");
  auto series = [](H5::Group& g, const char* name, const std::vector<double>& v) {
    hsize_t n = v.size();
    g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n)).write(v.data(), H5::PredType::NATIVE_DOUBLE);
  };
  for (const auto& r : results) {
    H5::Group g = group.createGroup(r.name);
    string_attribute(g, "quantity", r.what);
    string_attribute(g, "unit", r.unit);
    string_attribute(g, "note", r.note);
    string_attribute(g, "measure", r.measure);
    scalar_attribute(g, "rms_error", H5::PredType::NATIVE_DOUBLE, r.rms);
    scalar_attribute(g, "max_error", H5::PredType::NATIVE_DOUBLE, r.max);
    scalar_attribute(g, "error", H5::PredType::NATIVE_DOUBLE, r.error);
    scalar_attribute(g, "tolerance", H5::PredType::NATIVE_DOUBLE, r.tolerance);
    scalar_attribute(g, "relative", H5::PredType::NATIVE_INT, static_cast<int>(r.relative));
    scalar_attribute(g, "reference_peak", H5::PredType::NATIVE_DOUBLE, r.scale);
    scalar_attribute(g, "passed", H5::PredType::NATIVE_INT, static_cast<int>(r.passed));
    scalar_attribute(g, "points", H5::PredType::NATIVE_INT, static_cast<int>(r.points));
    scalar_attribute(g, "wall_time", H5::PredType::NATIVE_DOUBLE, wall_time);
    scalar_attribute(g, "steps", H5::PredType::NATIVE_INT, static_cast<int>(steps));
    series(g, "time", r.time);
    series(g, "value", r.value);
    series(g, "reference_time", r.reference_time);
    series(g, "reference_value", r.reference_value);
    series(g, "run_value", r.run_value);
  }
  impl_->file.flush(H5F_SCOPE_GLOBAL);
}

void Output::flush() {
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
        append(impl_->stats[k], v, start, H5::PredType::NATIVE_DOUBLE);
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
      append(impl_->probe_time[q], t, impl_->probe_rows, H5::PredType::NATIVE_DOUBLE);
      if (w == 1) append(impl_->probe_value[q], v, impl_->probe_rows, H5::PredType::NATIVE_DOUBLE);
      else append_rows(impl_->probe_value[q], v, impl_->probe_rows, w);
    }
    impl_->probe_rows += rows;
    pending_probes_.clear();
  }
  if (bodies_ > 0 && !pending_body_time_.empty()) {
    const std::size_t steps = pending_body_time_.size();
    for (std::size_t b = 0; b < bodies_; ++b) {
      auto& sets = impl_->body_sets[b];
      append(sets[0], pending_body_time_, impl_->body_rows, H5::PredType::NATIVE_DOUBLE);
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
    pending_body_time_.clear();
    pending_bodies_.clear();
  }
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
    for (std::size_t f = 0; f < frame_times_.size(); ++f) {
      const std::size_t n = frame_sizes_[f];  // water that spills out of the tank leaves later frames
      const std::string g = fmt::format("{}:/frames/{:06d}", h5, f);
      x << fmt::format("<Grid Name=\"frame{:06d}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n", f, frame_times_[f]);
      x << fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
      x << fmt::format("<Geometry GeometryType=\"{}\"><DataItem Dimensions=\"{} {}\" NumberType=\"Float\" "
                       "Precision=\"8\" Format=\"HDF\">{}/position</DataItem></Geometry>\n",
                       dimension_ == 2 ? "XY" : "XYZ", n, dimension_, g);
      for (const auto& name : fields_) {
        if (name == "position") continue;
        const bool vec = name == "velocity";
        const bool kind = name == "kind";
        x << fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\"><DataItem Dimensions=\"{}{}\" "
                         "NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}/{}</DataItem></Attribute>\n",
                         name, vec ? "Vector" : "Scalar", n, vec ? fmt::format(" {}", dimension_) : "",
                         kind ? "UChar" : "Float", kind ? 1 : 8, g, name);
      }
      x << "</Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
  }
  std::filesystem::rename(tmp, xpath);
}

template void Output::write_frame<2>(double, const Particles<2>&);
template void Output::write_frame<3>(double, const Particles<3>&);

}  // namespace flotsam
