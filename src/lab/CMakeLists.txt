# The traversal laboratory: ray-capture files, kernel runs with per-ray costs, cost images and
# kernel comparisons (the `trace --counters`, `heatmap` and `compare-kernels` commands).
add_library(rs_lab STATIC capture_files.cpp kernel_run.cpp cost_summary.cpp heatmap.cpp compare_kernels.cpp raster.cpp)
target_link_libraries(rs_lab PUBLIC rs_integrator TBB::tbb PRIVATE OpenEXR::OpenEXR rs_stb)
