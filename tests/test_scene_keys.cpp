// docs/scene-files.md documents every key the scene loader reads, and no other: the keys of its YAML
// block (with the commented alternatives, `# key:` at a key's indentation) against the keys the loader
// declares while it reads the shipped scenes and tests/data/scene_keys_*.yaml.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "checked_yaml.hpp"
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

// The keys of the docs' YAML block, as paths: list entries as "[]".
std::set<std::string> documented_keys(const std::string& file) {
  std::ifstream in(file);
  std::set<std::string> keys;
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
