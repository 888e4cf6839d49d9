# Benchmarks: run_benchmark.py times the flotsam program on a 3D dam break; product_bench times the
# pressure system's product on its own.
add_executable(product_bench product_bench.cpp)
target_link_libraries(product_bench PRIVATE flotsam_fluid flotsam_warnings)
