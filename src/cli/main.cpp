// raystream command line: render, info, trace, merge, heatmap, compare-kernels.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"raystream: a CPU path tracer with local ray-stream tracing and SIMD shading"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "raystream 0.1");
  rs::cli::RenderArgs render_args;
  rs::cli::InfoArgs info_args;
  rs::cli::TraceArgs trace_args;
  rs::cli::MergeArgs merge_args;
  rs::cli::HeatmapArgs heatmap_args;
  rs::cli::CompareArgs compare_args;
  CLI::App* render = rs::cli::add_render(app, render_args);
  CLI::App* info = rs::cli::add_info(app, info_args);
  CLI::App* trace = rs::cli::add_trace(app, trace_args);
  CLI::App* merge = rs::cli::add_merge(app, merge_args);
  CLI::App* heatmap = rs::cli::add_heatmap(app, heatmap_args);
  CLI::App* compare = rs::cli::add_compare(app, compare_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "raystream: %s (see raystream --help)\n", e.what());
    return 2;
  }
  try {
    if (render->parsed()) return rs::cli::run_render(render_args);
    if (info->parsed()) return rs::cli::run_info(info_args);
    if (trace->parsed()) return rs::cli::run_trace(trace_args);
    if (merge->parsed()) return rs::cli::run_merge(merge_args);
    if (heatmap->parsed()) return rs::cli::run_heatmap(heatmap_args);
    if (compare->parsed()) return rs::cli::run_compare(compare_args);
  } catch (const rs::InputError& e) {
    std::fprintf(stderr, "raystream: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "raystream: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raystream: internal error: %s\n", e.what());
    return 1;
  }
  return 2;
}
