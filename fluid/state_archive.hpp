// The state of a run between two steps, by name, for a checkpoint (src/checkpoint.hpp writes it to a
// file). Each part of the simulation puts what it carries from one step to the next and takes it back
// on resume: a resumed run then takes the path the uninterrupted one took. Values are kept bit for bit
// (doubles as doubles, integers as 64-bit integers), so that a run resumed on one thread reproduces it
// exactly.
#pragma once
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flotsam {

class StateArchive {
 public:
  using Reals = std::vector<double>;
  using Integers = std::vector<std::int64_t>;

  void put(const std::string& name, Reals v) { reals_[name] = std::move(v); }
  void put_integers(const std::string& name, Integers v) { integers_[name] = std::move(v); }
  void put(const std::string& name, double v) { reals_[name] = {v}; }
  void put_integer(const std::string& name, std::int64_t v) { integers_[name] = {v}; }
  void put_text(const std::string& name, std::string v) { texts_[name] = std::move(v); }
  // Eigen vectors and matrices (column-major), and arrays of them (one after the other)
  template <class Derived>
  void put(const std::string& name, const Eigen::MatrixBase<Derived>& m) {
    const auto& e = m.derived();
    put(name, Reals(e.data(), e.data() + e.size()));
  }
  template <class T, int R, int C>
  void put(const std::string& name, const std::vector<Eigen::Matrix<T, R, C>>& v) {
    Reals out;
    out.reserve(v.size() * R * C);
    for (const auto& m : v) out.insert(out.end(), m.data(), m.data() + R * C);
    put(name, std::move(out));
  }
  // arrays of integral or enumerated values
  template <class T>
  void put_integers(const std::string& name, const std::vector<T>& v) {
    Integers out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<std::int64_t>(v[i]);
    put_integers(name, std::move(out));
  }
  // raw bytes of trivially copyable records (a library's, such as contact points), 8 bytes to an integer
  void put_bytes(const std::string& name, const void* data, std::size_t bytes) {
    Integers out((bytes + 7) / 8, 0);
    if (bytes > 0) std::memcpy(out.data(), data, bytes);  // none: data may be null
    put_integers(name, std::move(out));
    put_integer(name + ".bytes", static_cast<std::int64_t>(bytes));
  }

  bool has(const std::string& name) const {
    return reals_.count(name) || integers_.count(name) || texts_.count(name);
  }
  const Reals& reals(const std::string& name) const { return find(reals_, name); }
  const Integers& integers(const std::string& name) const { return find(integers_, name); }
  const std::string& text(const std::string& name) const { return find(texts_, name); }
  double real(const std::string& name) const { return one(reals(name), name); }
  std::int64_t integer(const std::string& name) const { return one(integers(name), name); }
  template <class Derived>
  void get(const std::string& name, Eigen::MatrixBase<Derived>& m) const {
    const Reals& v = reals(name);
    auto& e = m.derived();
    if constexpr (Derived::SizeAtCompileTime == Eigen::Dynamic) {
      if constexpr (Derived::ColsAtCompileTime == 1) e.resize(static_cast<Eigen::Index>(v.size()));
    }
    if (static_cast<std::size_t>(e.size()) != v.size()) mismatch(name, v.size(), static_cast<std::size_t>(e.size()));
    std::copy(v.begin(), v.end(), e.data());
  }
  template <class T, int R, int C>
  void get(const std::string& name, std::vector<Eigen::Matrix<T, R, C>>& out) const {
    const Reals& v = reals(name);
    if (v.size() % (R * C) != 0) mismatch(name, v.size(), R * C);
    out.resize(v.size() / (R * C));
    for (std::size_t k = 0; k < out.size(); ++k) std::copy(v.begin() + k * R * C, v.begin() + (k + 1) * R * C, out[k].data());
  }
  template <class T>
  void get_integers(const std::string& name, std::vector<T>& out) const {
    const Integers& v = integers(name);
    out.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(v[i]);
  }
  void get_bytes(const std::string& name, void* data, std::size_t bytes) const {
    if (static_cast<std::size_t>(integer(name + ".bytes")) != bytes)
      throw std::runtime_error("checkpoint: '" + name + "' was written by a build with records of another size");
    if (bytes > 0) std::memcpy(data, integers(name).data(), bytes);
  }

  const std::map<std::string, Reals>& all_reals() const { return reals_; }
  const std::map<std::string, Integers>& all_integers() const { return integers_; }
  const std::map<std::string, std::string>& all_texts() const { return texts_; }

 private:
  template <class M>
  static const typename M::mapped_type& find(const M& m, const std::string& name) {
    const auto it = m.find(name);
    if (it == m.end()) throw std::runtime_error("checkpoint: it holds no '" + name + "'");
    return it->second;
  }
  template <class T>
  static T one(const std::vector<T>& v, const std::string& name) {
    if (v.size() != 1) mismatch(name, v.size(), 1);
    return v[0];
  }
  [[noreturn]] static void mismatch(const std::string& name, std::size_t got, std::size_t want) {
    throw std::runtime_error("checkpoint: '" + name + "' holds " + std::to_string(got) + " values where " +
                             std::to_string(want) + " were expected");
  }
  std::map<std::string, Reals> reals_;
  std::map<std::string, Integers> integers_;
  std::map<std::string, std::string> texts_;
};

}  // namespace flotsam
