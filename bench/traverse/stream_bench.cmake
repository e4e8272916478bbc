# Ray-stream benchmark (drst/orst vs single-ray and Embree rtcIntersect1/1M; results:
# RESULTS-stream.md). Included from bench/traverse/CMakeLists.txt.
add_executable(bench_stream ${CMAKE_CURRENT_LIST_DIR}/stream_bench.cpp)
target_link_libraries(bench_stream PRIVATE rs_traverse rs_traverse_research embree TBB::tbb CLI11::CLI11)
target_include_directories(bench_stream PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_stream PRIVATE RS_SCENES_DIR="${RS_SCENES_DIR}")
