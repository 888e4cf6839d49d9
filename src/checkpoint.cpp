#include "checkpoint.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

#include "version.hpp"

namespace flotsam {

namespace {
// FNV-1a, 64 bits: a file's contents, to see that it is the one the run read
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The files the scene read, a line each: the key that names them, the path and its contents' hash
std::string scene_files(const Scene& s) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto* list : {&s.bodies, &s.obstacles})
    for (const auto& b : *list)
      if (const auto* mesh = std::get_if<MeshSpec>(&b.shape)) files.emplace_back(fmt::format("{} '{}' shape mesh", list == &s.bodies ? "body" : "obstacle", b.name), mesh->path);
  if (!s.tank.motion.file_path.empty()) files.emplace_back("tank.motion.file", s.tank.motion.file_path);
  for (const auto& v : s.validation)
    if (!v.file_path.empty()) files.emplace_back(fmt::format("validation '{}' reference", v.name), v.file_path);
  std::string lines;
  for (const auto& [key, path] : files) lines += fmt::format("{}\t{}\t{:016x}\n", key, path, fnv1a(file_contents(path)));
  return lines;
}

// The resolved scene as key -> value: "fluid.spacing" -> "0.01", "bodies[0].density" -> "500"
void flatten(const YAML::Node& n, const std::string& key, std::map<std::string, std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, key.empty() ? kv.first.as<std::string>() : key + "." + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (const auto& e : n) scalars = scalars && e.IsScalar();
    if (scalars) {  // a list of numbers or names is one value
      YAML::Emitter e;
      e << YAML::Flow << n;
      out[key] = e.c_str();
      return;
    }
    for (std::size_t k = 0; k < n.size(); ++k) flatten(n[k], fmt::format("{}[{}]", key, k), out);
  } else {
    out[key] = n.IsNull() ? "~" : n.as<std::string>();
  }
}

// keys a resumed run may change (with all below them): they do not change the path the run takes up
// to its end
const char* const changeable[] = {"time.end", "output.every", "output.file", "output.checkpoint_every", "health"};
bool may_change(const std::string& key) {
  for (const char* k : changeable)
    if (key == k || key.rfind(std::string(k) + ".", 0) == 0) return true;
  return false;
}

void check(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw std::runtime_error(fmt::format("checkpoint {}: {} ({})", path, what, std::strerror(errno)));
}

// data sets of any depth below "/", by their path without the leading group
struct Visit {
  std::vector<std::string> datasets;
};
herr_t visit_object(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET) static_cast<Visit*>(data)->datasets.emplace_back(name);
  return 0;
}
}  // namespace

std::string checkpoint_path(const std::string& output_path) {
  std::filesystem::path p(output_path);
  p.replace_extension(".checkpoint.h5");
  return p.string();
}

void put_scene(StateArchive& a, const Scene& scene) {
  a.put_text("scene/resolved", to_yaml(scene));
  a.put_text("scene/hash", fmt::format("{:016x}", fnv1a(to_yaml(scene))));  // FNV-1a of the resolved scene
  a.put_text("scene/program_version", FLOTSAM_VERSION);
  a.put_text("scene/files", scene_files(scene));
}

std::vector<std::string> changeable_key_paths() { return {std::begin(changeable), std::end(changeable)}; }

std::string changeable_keys() {
  std::string text;
  const std::size_t n = std::size(changeable);
  for (std::size_t k = 0; k < n; ++k)
    text += fmt::format("{}{}{}", k == 0 ? "" : k + 1 < n ? ", " : " and ", changeable[k],
                        std::string(changeable[k]).find('.') == std::string::npos ? ".*" : "");
  return text;
}

std::vector<std::string> scene_changes(const StateArchive& a, const Scene& scene) {
  std::vector<std::string> changes;
  if (a.text("scene/program_version") != FLOTSAM_VERSION)
    changes.push_back(fmt::format("it was written by flotsam {}, this is {}", a.text("scene/program_version"), FLOTSAM_VERSION));
  std::map<std::string, std::string> then, now;
  flatten(YAML::Load(a.text("scene/resolved")), "", then);
  flatten(YAML::Load(to_yaml(scene)), "", now);
  for (const auto& [key, value] : then) {
    if (may_change(key)) continue;
    const auto it = now.find(key);
    if (it == now.end()) changes.push_back(fmt::format("{}: {} in the checkpoint, not in the scene now", key, value));
    else if (it->second != value) changes.push_back(fmt::format("{}: {} in the checkpoint, {} now", key, value, it->second));
  }
  for (const auto& [key, value] : now)
    if (!may_change(key) && !then.count(key)) changes.push_back(fmt::format("{}: {} now, not in the checkpoint", key, value));
  if (const std::string files = scene_files(scene); files != a.text("scene/files")) {
    // the lines that differ: key, path and hash
    std::istringstream was(a.text("scene/files")), is(files);
    std::vector<std::string> x, y;
    for (std::string l; std::getline(was, l);) x.push_back(l);
    for (std::string l; std::getline(is, l);) y.push_back(l);
    for (const auto& l : y)
      if (std::find(x.begin(), x.end(), l) == x.end())
        changes.push_back(fmt::format("the {} file {} is not the one the run read", l.substr(0, l.find('\t')),
                                      l.substr(l.find('\t') + 1, l.rfind('\t') - l.find('\t') - 1)));
  }
  return changes;
}

void write_checkpoint(const std::string& path, const StateArchive& a) {
  const std::string tmp = path + ".tmp";
  H5::Exception::dontPrint();
  try {
    // Every byte checksummed: the latest format's metadata carries checksums, and each record's values
    // are chunks under HDF5's Fletcher-32 filter, which HDF5 checks on every read.
    H5::FileAccPropList fapl;
    fapl.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    H5::H5File f(tmp, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
    H5::LinkCreatPropList groups;
    H5Pset_create_intermediate_group(groups.getId(), 1);
    const auto dataset = [&](const std::string& name, const H5::DataType& type, hsize_t n, const void* data) {
      H5::DataSpace space(1, &n);
      H5::DSetCreatPropList checksummed;
      if (n > 0) {
        const hsize_t chunk = std::min<hsize_t>(n, hsize_t{1} << 20);
        checksummed.setChunk(1, &chunk);
        checksummed.setFletcher32();
      }
      H5::DataSet ds = f.createDataSet(name, type, space, checksummed, H5::DSetAccPropList::DEFAULT, groups);
      if (n > 0) ds.write(data, type);
    };
    for (const auto& [name, v] : a.all_reals()) dataset("reals/" + name, H5::PredType::NATIVE_DOUBLE, v.size(), v.data());
    for (const auto& [name, v] : a.all_integers()) dataset("integers/" + name, H5::PredType::NATIVE_INT64, v.size(), v.data());
    for (const auto& [name, v] : a.all_texts()) dataset("texts/" + name, H5::PredType::NATIVE_CHAR, v.size(), v.data());
    f.close();
  } catch (const H5::Exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("checkpoint {}: writing it failed ({}); the last checkpoint is kept", path, e.getDetailMsg()));
  }
  // on disk before it replaces the last one, and the rename on disk before the run goes on
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  check(fd >= 0 && ::fsync(fd) == 0, path, "flushing it to disk failed");
  ::close(fd);
  check(std::rename(tmp.c_str(), path.c_str()) == 0, path, "renaming it into place failed");
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  if (const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); d >= 0) {
    ::fsync(d);
    ::close(d);
  }
}

StateArchive read_checkpoint(const std::string& path) {
  H5::Exception::dontPrint();
  if (!std::filesystem::exists(path))
    throw std::runtime_error(fmt::format("checkpoint {}: no such file (the run wrote none: give its scene "
                                         "output.checkpoint_every, or stop it with SIGINT or SIGTERM)", path));
  StateArchive a;
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    Visit v;
    if (H5Ovisit(f.getId(), H5_INDEX_NAME, H5_ITER_NATIVE, visit_object, &v) < 0)
      throw H5::FileIException("H5Ovisit", "its records cannot be listed");
    for (const auto& name : v.datasets) {
      H5::DataSet ds = f.openDataSet(name);
      const hsize_t n = ds.getSpace().getSimpleExtentNpoints();
      const auto slash = name.find('/');
      const std::string kind = name.substr(0, slash), key = name.substr(slash + 1);
      if (kind == "reals") {
        std::vector<double> x(n);
        if (n > 0) ds.read(x.data(), H5::PredType::NATIVE_DOUBLE);
        a.put(key, std::move(x));
      } else if (kind == "integers") {
        std::vector<std::int64_t> x(n);
        if (n > 0) ds.read(x.data(), H5::PredType::NATIVE_INT64);
        a.put_integers(key, std::move(x));
      } else if (kind == "texts") {
        std::string x(n, '\0');
        if (n > 0) ds.read(x.data(), H5::PredType::NATIVE_CHAR);
        a.put_text(key, std::move(x));
      }
    }
  } catch (const H5::Exception& e) {
    // a checksum that does not match (HDF5's metadata or a record's Fletcher-32), or a file cut short
    throw std::runtime_error(fmt::format("checkpoint {}: it is damaged or not a checkpoint, and nothing was resumed "
                                         "(HDF5: {}, in {}); resume from an earlier copy, or run the scene again",
                                         path, e.getDetailMsg(), e.getFuncName()));
  }
  if (!a.has("scene/resolved")) throw std::runtime_error(fmt::format("checkpoint {}: it is not a flotsam checkpoint", path));
  return a;
}

}  // namespace flotsam
