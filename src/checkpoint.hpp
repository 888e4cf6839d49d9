// A run's checkpoint: RUN.checkpoint.h5 beside its output RUN.h5, holding the whole state of the run at
// the end of a step (state_archive.hpp), the resolved scene it ran, and the output's row counts then.
// Written to RUN.checkpoint.h5.tmp, flushed to disk and renamed over the last one, so that a crash
// while writing leaves the previous checkpoint whole. `flotsam run SCENE --resume RUN.h5` reads it
// (docs/reliability.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene.hpp"
#include "state_archive.hpp"

namespace flotsam {

std::string checkpoint_path(const std::string& output_path);  // RUN.h5 -> RUN.checkpoint.h5

// Puts the scene into the archive: its resolved text and that text's hash, and the contents' hash of
// each file it reads (meshes, motion tables, reference tables).
void put_scene(StateArchive& a, const Scene& scene);
// Why the scene cannot resume this checkpoint: each key whose value differs (with both values), and
// each file it reads whose contents changed. Empty: it can. Keys that do not change the run's path
// (time.end, output.every, output.file, output.checkpoint_every, health.*) may differ.
std::vector<std::string> scene_changes(const StateArchive& a, const Scene& scene);
std::string changeable_keys();  // those keys, as a list in words: "time.end, ..., health.*"
std::vector<std::string> changeable_key_paths();  // the same as scene paths (a section: all below it)

void write_checkpoint(const std::string& path, const StateArchive& a);
StateArchive read_checkpoint(const std::string& path);  // throws a message naming the file

}  // namespace flotsam
