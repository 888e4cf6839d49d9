# The scene loader's libFuzzer target: configure with the `fuzz` preset (clang), run with tools/fuzz.sh.
add_executable(scene_loader_fuzzer scene_loader_fuzzer.cpp)
target_link_libraries(scene_loader_fuzzer PRIVATE flotsam_app flotsam_warnings)
target_link_options(scene_loader_fuzzer PRIVATE -fsanitize=fuzzer)
