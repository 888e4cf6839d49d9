// Checkpoints (src/checkpoint.hpp): the archive's values read back from the file bit for bit, and a
// resume refused for a changed scene, naming each key and file. The resume itself, a run stopped and
// resumed against the uninterrupted one, is tools/resume_test.py's (tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "checkpoint.hpp"

using namespace flotsam;

namespace {
std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("flotsam_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

TEST_CASE("a checkpoint's values read back from its file bit for bit", "[checkpoint]") {
  const auto dir = fresh_directory("checkpoint_values");
  const std::string path = (dir / "run.checkpoint.h5").string();
  StateArchive a;
  const std::vector<double> reals{1.0 / 3, -0.0, std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity(), 6.02e23};
  a.put("particles/position", reals);
  a.put("empty", std::vector<double>{});
  a.put_integers("counters", std::vector<std::int64_t>{-1, std::numeric_limits<std::int64_t>::max(), 0});
  a.put_text("scene/resolved", "name: x\nfluid: { spacing: 0.01 }\n");
  struct Record {
    double d;
    std::int32_t i;
  } record{2.5, -7};
  a.put_bytes("records", &record, sizeof record);
  write_checkpoint(path, a);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  const StateArchive b = read_checkpoint(path);
  const auto& back = b.reals("particles/position");
  REQUIRE(back.size() == reals.size());
  CHECK(std::memcmp(back.data(), reals.data(), reals.size() * sizeof(double)) == 0);  // -0 and NaN too
  CHECK(b.reals("empty").empty());
  CHECK(b.integers("counters") == a.integers("counters"));
  CHECK(b.text("scene/resolved") == a.text("scene/resolved"));
  Record r{};
  b.get_bytes("records", &r, sizeof r);
  CHECK(r.d == 2.5);
  CHECK(r.i == -7);
  CHECK_THROWS_WITH(b.reals("particles/velocity"), Catch::Contains("it holds no 'particles/velocity'"));
  CHECK_THROWS_WITH(b.real("particles/position"), Catch::Contains("holds 6 values where 1 were expected"));
  CHECK_THROWS_WITH(read_checkpoint((dir / "none.checkpoint.h5").string()), Catch::Contains("no such file"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a resume is refused for a changed scene, each changed key and file named", "[checkpoint]") {
  const auto dir = fresh_directory("checkpoint_scene");
  std::ofstream((dir / "angle.csv").string()) << "time,angle\n0,0\n1,0.1\n2,0\n";
  const std::string scene = (dir / "tank.yaml").string();
  std::ofstream(scene) << R"(name: tank
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1 }
tank:
  size: [0.3, 0.2]
  walls: [left, right, bottom]
  motion: { kind: table, quantity: rotation, file: angle.csv, pivot: [0.15, 0] }
water:
  - box: { min: [0, 0], max: [0.3, 0.1] }
)";
  StateArchive a;
  put_scene(a, load_scene(scene));
  CHECK(scene_changes(a, load_scene(scene)).empty());
  // what does not change the run's path up to its end
  CHECK(scene_changes(a, load_scene(scene, {"time.end=2", "health.energy_gain=0.5", "output.every=0.05",
                                            "output.checkpoint_every=0.1"}))
            .empty());
  const auto changed = scene_changes(a, load_scene(scene, {"fluid.spacing=0.011", "fluid.viscosity=2e-6"}));
  REQUIRE(changed.size() == 2);
  CHECK(changed[0] == "fluid.spacing: 0.01 in the checkpoint, 0.011 now");
  CHECK(changed[1] == "fluid.viscosity: 1e-06 in the checkpoint, 2e-06 now");
  std::ofstream((dir / "angle.csv").string()) << "time,angle\n0,0\n1,0.2\n2,0\n";  // the same keys, another table
  const auto table = scene_changes(a, load_scene(scene));
  REQUIRE(table.size() == 1);
  CHECK_THAT(table[0], Catch::Contains("the tank.motion.file file") && Catch::Contains("angle.csv is not the one the run read"));
  std::filesystem::remove_all(dir);
}

// One flipped bit anywhere in a checkpoint is either refused as damage or falls where the file holds
// nothing (free space); it never reads back as other values (HDF5's metadata checksums and each record's
// Fletcher-32).
TEST_CASE("a checkpoint with one flipped bit is refused or reads back unchanged", "[checkpoint]") {
  const auto dir = fresh_directory("checkpoint_damage");
  const std::string path = (dir / "run.checkpoint.h5").string(), damaged = (dir / "damaged.checkpoint.h5").string();
  StateArchive a;
  std::vector<double> position(3000);
  for (std::size_t i = 0; i < position.size(); ++i) position[i] = 0.001 * static_cast<double>(i) + 1.0 / 7;
  a.put("particles/position", position);
  a.put_integers("output/rows", std::vector<std::int64_t>{12, 24000, 300, 300, 300});
  a.put_text("scene/resolved", "name: x\nfluid: { spacing: 0.01 }\n");
  write_checkpoint(path, a);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  REQUIRE(bytes.size() > position.size() * sizeof(double));
  int refused = 0, unchanged = 0;
  std::vector<std::string> silently_other;
  for (std::size_t at = 0; at < bytes.size(); at += 13) {  // every 13th byte: each region of the file
    std::string copy = bytes;
    copy[at] = static_cast<char>(copy[at] ^ (1 << (at % 8)));
    std::ofstream(damaged, std::ios::binary | std::ios::trunc).write(copy.data(), static_cast<std::streamsize>(copy.size()));
    try {
      const StateArchive b = read_checkpoint(damaged);
      if (b.all_reals() == a.all_reals() && b.all_integers() == a.all_integers() && b.all_texts() == a.all_texts()) ++unchanged;
      else silently_other.push_back(std::to_string(at));
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("it is damaged or not a checkpoint, and nothing was resumed"));
      ++refused;
    }
  }
  INFO("bytes " << bytes.size() << ", refused " << refused << ", unchanged " << unchanged);
  CHECK(silently_other.empty());
  CHECK(refused > 0.9 * position.size() * sizeof(double) / 13);  // at least every flip in the positions' bytes
  std::filesystem::remove_all(dir);
}
