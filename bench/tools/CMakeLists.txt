# Helpers of the bench suite that are not benchmarks.
add_executable(bench_to_ppm to_ppm.cpp)
target_link_libraries(bench_to_ppm PRIVATE rs_stb)
