// Reading a YAML file that an engineer wrote, strictly: every key declared as it is read, every value
// checked, and every error naming the file, line, column and key (or the --set that gave it). The scene
// loader and the study loader share these.
#pragma once
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene_error.hpp"

namespace flotsam::checked_yaml {

struct Context {
  std::string file;
  std::vector<std::string> overridden;  // keys set from the command line, in message form
};

inline std::string location(const Context& c, const YAML::Node& n, const std::string& path) {
  for (const auto& o : c.overridden)
    if (path == o || path.starts_with(o + ".") || path.starts_with(o + "[")) return "--set " + o;
  if (!n.IsDefined()) return c.file;  // a key the file does not give
  const YAML::Mark m = n.Mark();
  if (m.line < 0) {  // made by a --set: a mapping on the way to the key it set
    for (const auto& o : c.overridden)
      if (o.starts_with(path + ".") || o.starts_with(path + "[")) return "--set " + o;
    return c.file;
  }
  return fmt::format("{}:{}:{}", c.file, m.line + 1, m.column + 1);
}

[[noreturn]] inline void fail(const Context& c, const YAML::Node& n, const std::string& path,
                       const std::string& msg) {
  throw SceneError(fmt::format("{}: {}: {}", location(c, n, path), path, msg));
}

inline std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t t = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] != b[j - 1])});
      prev = t;
    }
  }
  return d[b.size()];
}

// While one lives on this thread, every key a Map declares is recorded by its path, list indices as
// "[]" (bodies[].shape): the keys a loader knows, which a test compares with the docs.
class KeyRecorder {
 public:
  KeyRecorder() : previous_(active()) { active() = this; }
  ~KeyRecorder() { active() = previous_; }
  KeyRecorder(const KeyRecorder&) = delete;
  KeyRecorder& operator=(const KeyRecorder&) = delete;
  const std::set<std::string>& keys() const { return keys_; }
  static void record(const std::string& path) {
    if (!active()) return;
    std::string out;
    for (std::size_t i = 0; i < path.size(); ++i) {
      out += path[i];
      if (path[i] == '[') {
        while (i + 1 < path.size() && path[i + 1] != ']') ++i;
      }
    }
    active()->keys_.insert(out);
  }

 private:
  static KeyRecorder*& active() {
    static thread_local KeyRecorder* current = nullptr;
    return current;
  }
  KeyRecorder* previous_;
  std::set<std::string> keys_;
};

// A mapping whose keys are declared as they are read; finish() rejects every other key.
class Map {
 public:
  Map(const Context& c, const YAML::Node& n, std::string path) : c_(c), n_(n), path_(std::move(path)) {
    if (!n.IsMap()) fail(c, n, path_.empty() ? "scene" : path_, "expected a mapping (key: value), got " + show(n));
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& kv : n) {  // the fuzzer's find: a sequence or a mapping as a key
      if (!kv.first.IsScalar())
        fail(c, kv.first, path_.empty() ? "scene" : path_, "expected a key (a name), got " + show(kv.first));
      // yaml-cpp keeps both and answers for the first: a second one would be ignored without a word
      for (const auto& [key, mark] : seen)
        if (key == kv.first.Scalar())
          fail(c, kv.first, path_.empty() ? key : path_ + "." + key,
               fmt::format("given twice in this mapping, first at line {}", mark.line + 1));
      seen.emplace_back(kv.first.Scalar(), kv.first.Mark());
    }
  }
  YAML::Node operator[](const std::string& key) {
    allowed_.push_back(key);
    KeyRecorder::record(path(key));
    return n_[key];
  }
  bool has(const std::string& key) const { return n_[key].IsDefined() && !n_[key].IsNull(); }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const YAML::Node& node() const { return n_; }
  const Context& context() const { return c_; }
  [[noreturn]] void missing(const std::string& key, const std::string& what) const {
    // A misspelling of the missing key is the likeliest cause: point at it.
    for (const auto& kv : n_) {
      const std::string other = kv.first.as<std::string>();
      if (other != key && edit_distance(other, key) <= 2) {
        fail(c_, kv.first, path(other),
             fmt::format("unknown key; did you mean '{}'? ({} is required: {})", key, path(key), what));
      }
    }
    fail(c_, n_, path(key), "required key is missing (" + what + ")");
  }
  // Fails at a key that is none of `keys` but a misspelling of one of them (none given: nothing).
  void misspelt(const std::vector<std::string>& keys) const {
    for (const auto& kv : n_) {
      const std::string other = kv.first.as<std::string>();
      for (const auto& key : keys)
        if (other != key && edit_distance(other, key) <= 2 && !n_[key].IsDefined())
          fail(c_, kv.first, path(other), fmt::format("unknown key; did you mean '{}'?", key));
    }
  }
  void finish() const {
    for (const auto& kv : n_) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed_.begin(), allowed_.end(), key) != allowed_.end()) continue;
      std::string hint;
      for (const auto& a : allowed_)
        if (edit_distance(key, a) <= 2) hint = fmt::format("; did you mean '{}'?", a);
      fail(c_, kv.first, path(key),
           fmt::format("unknown key (expected one of: {}){}", fmt::join(allowed_, ", "), hint));
    }
  }

 private:
  const Context& c_;
  const YAML::Node n_;
  std::string path_;
  std::vector<std::string> allowed_;
};

inline double to_number(const Context& c, const YAML::Node& n, const std::string& path, const std::string& what) {
  if (n.IsScalar()) {
    try {
      const double v = n.as<double>();
      if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {
    }
  }
  fail(c, n, path, fmt::format("expected {}, got {}", what, show(n)));
}

// A number with optional default, checked against [lo, hi] (open ends where asked).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
};
constexpr Range positive{0.0, std::numeric_limits<double>::infinity(), true, false};
constexpr Range non_negative{0.0, std::numeric_limits<double>::infinity(), false, false};

inline double number(Map& m, const std::string& key, const std::string& what, Range r = {},
              const double* fallback = nullptr) {
  const YAML::Node n = m[key];
  const std::string path = m.path(key);
  if (!m.has(key)) {
    if (fallback) return *fallback;
    m.missing(key, what);
  }
  const double v = to_number(m.context(), n, path, what);
  const bool ok = (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
  if (!ok)
    fail(m.context(), n, path,
         fmt::format("expected {} in {}{}, {}{}, got {}", what, r.lo_open ? "(" : "[", r.lo, r.hi,
                     r.hi_open ? ")" : "]", n.Scalar()));
  return v;
}
inline double number(Map& m, const std::string& key, const std::string& what, Range r, double fallback) {
  return number(m, key, what, r, &fallback);
}

inline int integer(Map& m, const std::string& key, const std::string& what, int lo, int hi, int fallback) {
  const YAML::Node n = m[key];
  if (!m.has(key)) return fallback;
  int v = 0;
  try {
    v = n.as<int>();
  } catch (const YAML::Exception&) {
    fail(m.context(), n, m.path(key), fmt::format("expected {} (a whole number), got {}", what, show(n)));
  }
  if (v < lo || v > hi)
    fail(m.context(), n, m.path(key), fmt::format("expected {} from {} to {}, got {}", what, lo, hi, v));
  return v;
}

inline std::string choice(Map& m, const std::string& key, const std::vector<std::string>& options,
                   const std::string& fallback) {
  const YAML::Node n = m[key];
  if (!m.has(key)) {
    if (!fallback.empty()) return fallback;
    m.missing(key, fmt::format("one of: {}", fmt::join(options, ", ")));
  }
  if (n.IsScalar() && std::find(options.begin(), options.end(), n.Scalar()) != options.end())
    return n.Scalar();
  fail(m.context(), n, m.path(key), fmt::format("expected one of: {}, got {}", fmt::join(options, ", "), show(n)));
}

inline bool boolean(Map& m, const std::string& key, bool fallback) {
  const YAML::Node n = m[key];
  if (!m.has(key)) return fallback;
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  fail(m.context(), n, m.path(key), "expected true or false, got " + show(n));
}

inline std::string text(Map& m, const std::string& key, const std::string& fallback) {
  const YAML::Node n = m[key];
  if (!m.has(key)) return fallback;
  if (!n.IsScalar()) fail(m.context(), n, m.path(key), "expected a text, got " + show(n));
  return n.Scalar();
}

inline std::vector<double> vector(const Context& c, const YAML::Node& n, const std::string& path, int dim,
                           const std::string& what) {
  if (!n.IsSequence() || static_cast<int>(n.size()) != dim)
    fail(c, n, path, fmt::format("expected {} as a list of {} numbers, got {}", what, dim, show(n)));
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i)
    v.push_back(to_number(c, n[i], fmt::format("{}[{}]", path, i), what));
  return v;
}

inline std::vector<double> vector(Map& m, const std::string& key, int dim, const std::string& what,
                           const std::vector<double>& fallback = {}) {
  const YAML::Node n = m[key];
  if (!m.has(key)) {
    if (!fallback.empty()) return fallback;
    m.missing(key, what);
  }
  return vector(m.context(), n, m.path(key), dim, what);
}

inline std::vector<std::string> choices(Map& m, const std::string& key, const std::vector<std::string>& options,
                                 const std::vector<std::string>& fallback) {
  const YAML::Node n = m[key];
  if (!m.has(key)) return fallback;
  if (!n.IsSequence()) fail(m.context(), n, m.path(key), "expected a list, got " + show(n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string p = fmt::format("{}[{}]", m.path(key), i);
    if (!e.IsScalar() || std::find(options.begin(), options.end(), e.Scalar()) == options.end())
      fail(m.context(), e, p, fmt::format("expected one of: {}, got {}", fmt::join(options, ", "), show(e)));
    if (std::find(out.begin(), out.end(), e.Scalar()) != out.end())
      fail(m.context(), e, p, fmt::format("'{}' is listed twice", e.Scalar()));
    out.push_back(e.Scalar());
  }
  return out;
}

}  // namespace flotsam::checked_yaml
