# Traversal benchmark: our kernels against Embree on the same rays (results: RESULTS-traverse.md).
add_executable(bench_traverse traverse_bench.cpp)
target_link_libraries(bench_traverse PRIVATE rs_traverse rs_traverse_research embree TBB::tbb CLI11::CLI11)
target_include_directories(bench_traverse PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_traverse PRIVATE RS_SCENES_DIR="${RS_SCENES_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/stream_bench.cmake)  # bench_stream (ray-stream kernels)
