// The scene's keys agree in the places that name them, against docs/scene-files.md's YAML block (with
// the commented alternatives, `# key:` at a key's indentation): the keys the loader declares while it
// reads the shipped scenes and tests/data/scene_keys_*.yaml, the keys to_yaml writes back (and that
// what it writes reads back the same), and the keys a resume may change (checkpoint.cpp).
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "checked_yaml.hpp"
#include "checkpoint.hpp"
#include "scene.hpp"

using namespace flotsam;

namespace {

// The keys of a flow mapping's text, "{ a: 1, b: { c: 2 } }" -> a, b, b.c, each under `prefix`.
void flow_keys(const std::string& text, const std::string& prefix, std::set<std::string>& out) {
  std::vector<std::string> stack{prefix};
  std::string last = prefix;
  std::string word;
  int brackets = 0;  // inside [ ]: values, not keys
  for (char ch : text) {
    if (ch == '[') ++brackets;
    if (ch == ']') --brackets;
    if (ch == '{' && brackets == 0) stack.push_back(last);
    if (ch == '}' && brackets == 0 && stack.size() > 1) stack.pop_back();
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') {
      word += ch;
      continue;
    }
    if (ch == ':' && !word.empty() && brackets == 0 && stack.size() > 1) {
      last = stack.back() + "." + word;
      out.insert(last);
    }
    word.clear();
  }
}

// The keys of the docs' YAML block, as paths: list entries as "[]"; with notes, each key's comment
// (its line's and the continuation lines' below it).
std::set<std::string> documented_keys(const std::string& file, std::map<std::string, std::string>* notes = nullptr) {
  std::ifstream in(file);
  std::set<std::string> keys;
  std::string last;  // the last key's path, for its continuation lines
  const std::regex continuation(R"(^ {26,}#(.*)$)");
  std::vector<std::pair<int, std::string>> parents;  // indentation, path
  const std::regex key_line(R"(^( *)(- )?([a-z_]+):(.*)$)");
  const std::regex alternative(R"(^( *)# ([a-z_]+):(.*)$)");
  const std::regex flow_item(R"(^( *)- (\{.*)$)");
  bool in_block = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("```")) {
      in_block = !in_block && line == "```yaml";
      parents.clear();
      continue;
    }
    if (!in_block) continue;
    std::smatch m;
    if (notes && !last.empty() && std::regex_match(line, m, continuation)) {
      (*notes)[last] += " " + m[1].str();
      continue;
    }
    int indent = 0;
    std::string key, rest;
    bool item = false;
    if (std::regex_match(line, m, flow_item)) {  // "- { a: 1, b: 2 }": an entry of the parent's list
      while (!parents.empty() && parents.back().first >= static_cast<int>(m[1].length())) parents.pop_back();
      const std::string value = m[2].str().substr(0, m[2].str().find('#'));
      flow_keys(value, (parents.empty() ? "" : parents.back().second) + "[]", keys);
      continue;
    }
    if (std::regex_match(line, m, key_line)) {
      indent = static_cast<int>(m[1].length()) + (m[2].matched ? 2 : 0), item = m[2].matched, key = m[3], rest = m[4];
    } else if (std::regex_match(line, m, alternative) && m[1].length() < 30) {
      indent = static_cast<int>(m[1].length()), key = m[2], rest = m[3];
    } else {
      continue;
    }
    if (item) {  // "- key:" opens an entry of the parent's list, its keys at the key's indentation
      while (!parents.empty() && parents.back().first >= indent - 2) parents.pop_back();
      parents.emplace_back(indent - 2, (parents.empty() ? "" : parents.back().second) + "[]");
    }
    while (!parents.empty() && parents.back().first >= indent) parents.pop_back();
    const std::string path = parents.empty() ? key : parents.back().second + "." + key;
    keys.insert(path);
    last = path;
    if (notes && rest.find('#') != std::string::npos) (*notes)[path] = rest.substr(rest.find('#') + 1);
    const std::string value = rest.substr(0, rest.find('#'));
    flow_keys(value, path, keys);
    parents.emplace_back(indent, path);
  }
  return keys;
}

std::vector<std::string> scene_files() {
  std::vector<std::string> files;
  for (const char* dir : {"/scenes", "/scenes/stability", "/tests/data"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(FLOTSAM_SOURCE_DIR) + dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  return files;
}

}  // namespace

TEST_CASE("the scene docs document every key the loader reads, and only those", "[scene][docs]") {
  checked_yaml::KeyRecorder recorder;
  std::size_t loaded = 0;
  for (const auto& f : scene_files()) {
    try {
      load_scene(f);
      ++loaded;
    } catch (const SceneError&) {  // a scene of the error tests: its keys up to the error still count
    }
  }
  CHECK(loaded > 30);
  std::set<std::string> read = recorder.keys();
  const std::set<std::string> documented = documented_keys(FLOTSAM_SOURCE_DIR "/docs/scene-files.md");
  std::vector<std::string> undocumented, unread;
  for (const auto& k : read)
    if (!documented.count(k)) undocumented.push_back(k);
  for (const auto& k : documented)
    if (!read.count(k)) unread.push_back(k);
  CAPTURE(undocumented, unread);
  CHECK(read.size() > 100);
  CHECK(undocumented.empty());
  CHECK(unread.empty());
}

namespace {
// The keys of a YAML tree as paths, list entries as "[]" (the docs' form).
void tree_keys(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string path = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
      out.insert(path);
      tree_keys(kv.second, path, out);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) tree_keys(item, prefix + "[]", out);
  }
}
}  // namespace

TEST_CASE("to_yaml writes every shipped scene back in documented keys, and it reads back the same", "[scene][docs]") {
  const std::set<std::string> documented = documented_keys(FLOTSAM_SOURCE_DIR "/docs/scene-files.md");
  std::size_t written = 0;
  std::set<std::string> keys;
  for (const auto& f : scene_files()) {
    Scene s;
    try {
      s = load_scene(f);
    } catch (const SceneError&) {
      continue;
    }
    const std::string text = to_yaml(s);
    CAPTURE(f);
    CHECK(to_yaml(load_scene_text(text, f + " (resolved)")) == text);
    tree_keys(YAML::Load(text), "", keys);
    ++written;
  }
  CHECK(written > 30);
  std::vector<std::string> undocumented;
  for (const auto& k : keys)
    if (!documented.count(k)) undocumented.push_back(k);
  CAPTURE(undocumented);
  CHECK(keys.size() > 100);
  CHECK(undocumented.empty());
}

TEST_CASE("the keys a resume may change are documented scene keys", "[scene][docs][checkpoint]") {
  const std::set<std::string> documented = documented_keys(FLOTSAM_SOURCE_DIR "/docs/scene-files.md");
  const std::vector<std::string> changeable = changeable_key_paths();
  CHECK(changeable.size() >= 5);
  for (const auto& k : changeable) {
    CAPTURE(k);
    CHECK(documented.count(k) == 1);
  }
}

namespace {
// The value a key's note gives after "default " (up to two spaces, " /", ";" or " ("), or "" where it
// names none in a form a value can be compared with ("default: the scene's").
std::string documented_default(const std::string& note) {
  const std::size_t at = note.find("default ");
  if (at == std::string::npos) return "";
  std::string v = note.substr(at + 8);
  for (const char* end : {"  ", " /", ";", " ("}) v = v.substr(0, v.find(end));
  while (!v.empty() && (v.back() == ',' || v.back() == ' ')) v.pop_back();
  return v;
}

// The node at a docs path in a resolved scene, list entries "[]" taken at their first.
YAML::Node at_path(const YAML::Node& root, const std::string& path) {
  YAML::Node n;
  n.reset(root);
  std::size_t from = 0;
  while (n && from <= path.size()) {
    const std::size_t dot = path.find('.', from);
    std::string key = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    const bool entry = key.size() > 2 && key.ends_with("[]");
    if (entry) key.resize(key.size() - 2);
    if (!n.IsMap() || !n[key]) return YAML::Node();
    n.reset(n[key]);  // rebinds: operator= would assign into the tree
    if (entry) {
      if (!n.IsSequence() || n.size() == 0) return YAML::Node();
      n.reset(n[0]);
    }
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  return n;
}

// Whether the resolved value equals the documented default: numbers within round-off, lists of numbers
// entry by entry ("zeros": every entry 0), words as written. nullopt: not comparable (a default in words).
std::optional<bool> same_value(const YAML::Node& resolved, const std::string& documented) {
  const std::regex number(R"(^[-+]?[0-9.]+(e[-+]?[0-9]+)?$)"), word(R"(^[a-z_]+$)");
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  if (documented == "zeros") {
    if (!resolved.IsSequence()) return std::nullopt;
    for (const auto& x : resolved)
      if (x.as<double>() != 0) return false;
    return true;
  }
  if (std::regex_match(documented, number)) {
    if (!resolved.IsScalar()) return std::nullopt;
    return close(resolved.as<double>(), std::stod(documented));
  }
  if (documented.starts_with("[")) {
    const YAML::Node list = YAML::Load(documented);
    if (!resolved.IsSequence() || resolved.size() != list.size()) return std::nullopt;
    for (std::size_t k = 0; k < list.size(); ++k)
      if (!close(resolved[k].as<double>(), list[k].as<double>())) return false;
    return true;
  }
  if (std::regex_match(documented, word) && resolved.IsScalar()) return resolved.as<std::string>() == documented;
  return std::nullopt;
}

// A 2D scene that gives only what is required, with one of each list's entries.
const char* const minimal_scene = R"(dimension: 2
fluid: { spacing: 0.02 }
time: { end: 0.1 }
tank: { size: [1.0, 0.6] }
water: [ { box: { min: [0, 0], max: [0.4, 0.3] } } ]
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.06] }, density: 500, position: [0.7, 0.4], joint: { kind: hinge, pivot: [0.7, 0.45] } }
obstacles:
  - { name: pier, shape: { rectangle: [0.06, 0.1] }, position: [0.9, 0.06] }
probes:
  - { name: P1, kind: pressure, position: [0.1, 0.05] }
validation:
  - { name: v, quantity: { probe: P1 }, reference: { formula: "1000 * g * 0.25" }, tolerance: 0.5 }
)";
}  // namespace

TEST_CASE("the defaults docs/scene-files.md gives are the loader's", "[scene][docs]") {
  std::map<std::string, std::string> notes;
  documented_keys(FLOTSAM_SOURCE_DIR "/docs/scene-files.md", &notes);
  const YAML::Node resolved = YAML::Load(to_yaml(load_scene_text(minimal_scene, "minimal.yaml")));
  std::vector<std::string> compared, differ;
  for (const auto& [path, note] : notes) {
    const std::string documented = documented_default(note);
    const YAML::Node value = at_path(resolved, path);
    if (documented.empty() || !value) continue;
    const std::optional<bool> same = same_value(value, documented);
    if (!same) continue;
    compared.push_back(path);
    if (!*same) differ.push_back(fmt::format("{}: docs {}, loader {}", path, documented, YAML::Dump(value)));
  }
  CAPTURE(compared, differ);
  CHECK(compared.size() >= 35);
  CHECK(differ.empty());
}
