// `raystream heatmap`: cost images of the rays of one kind of a capture, per kernel and BVH.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <cstdio>
#include <sstream>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "core/error.h"
#include "lab/capture_files.h"
#include "lab/heatmap.h"
#include "lab/kernel_run.h"
#include "scenes/load_scene.h"
#include "scene/ray_file.h"

namespace rs::cli {

CLI::App* add_heatmap(CLI::App& app, HeatmapArgs& a) {
  CLI::App* c = app.add_subcommand("heatmap", "Cost images (node visits, triangle tests per pixel) of a capture's rays");
  c->footer(
      "Examples:\n"
      "  raystream render scene.glb --capture-rays cap -o s.exr\n"
      "  raystream heatmap scene.glb --capture cap --kernels single,orst -o cost.png --exr cost.exr\n"
      "  raystream heatmap scene.glb --capture cap --kind bounce1 --triangles watertight,moller -o b1.png\n"
      "  raystream heatmap scene.glb --capture cap --builds object,spatial -o builds.png\n"
      "Panels: every BVH build x triangle test x kernel, side by side; row 1 node visits, row 2 triangle tests, each a mean\n"
      "over the pixel's captured rays, linear from 0 to the scale under the row (default: the largest pixel\n"
      "rounded up to 1, 2 or 5 x 10^k). Grey: no captured ray. The EXR holds the raw means and ray counts.");
  c->add_option("scene", a.scene, "Scene file or builtin:NAME (as rendered)")->required();
  c->add_option("--capture", a.capture, "Capture folder (render --capture-rays)")->required();
  c->add_option("--kind", a.kind, "Ray kind: camera, bounceB or shadowB")->capture_default_str();
  c->add_option("--kernels", a.kernels, "Comma list of kernels")->capture_default_str();
  c->add_option("--triangles", a.triangles, "Comma list of triangle tests (BVH leaf layouts): watertight, moller")
      ->capture_default_str();
  c->add_option("--builds", a.builds, "Comma list of BVH builders: object (SAH object splits), spatial (SBVH)")
      ->capture_default_str();
  c->add_option("-o,--output", a.out, "Output PNG")->required();
  c->add_option("--exr", a.exr, "Also write the raw per-pixel means and ray counts as EXR channels here");
  add_number(c, "--node-scale", a.node_scale, "Top of the node-visit scale (default: automatic)");
  add_number(c, "--tri-scale", a.tri_scale, "Top of the triangle-test scale (default: automatic)");
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  return c;
}

int run_heatmap(const HeatmapArgs& a) {
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const std::vector<Kernel> kernels = parse_kernel_list(a.kernels);
  const auto split = [](const std::string& list, const char* flag) {
    std::vector<std::string> v;
    std::stringstream ss(list);
    for (std::string t; std::getline(ss, t, ',');) v.push_back(t);
    if (v.empty()) throw InputError(std::string(flag) + ": empty list");
    return v;
  };
  const std::vector<std::string> tests = split(a.triangles, "--triangles"), builds = split(a.builds, "--builds");
  for (const std::string& t : tests) parse_triangle_test(t);
  for (const std::string& b : builds)
    if (b != "object" && b != "spatial") throw InputError("--builds " + b + ": expected object or spatial");
  const lab::Capture cap = lab::read_capture(a.capture);
  const lab::CaptureFile* file = nullptr;
  for (const lab::CaptureFile& f : cap.files)
    if (f.name == a.kind) file = &f;
  if (!file) throw InputError("--kind " + a.kind + ": not in " + a.capture + "/capture.json");
  const std::vector<Ray> rays = read_rays(file->rays);
  const std::vector<lab::PixelSample> px = lab::read_pixels(file->pixels);
  if (px.size() != rays.size()) throw InputError(file->pixels + ": not one record per ray of " + file->rays);
  const lab::RayArrays soa(rays);
  const Scene scene = load_scene(a.scene);
  std::vector<lab::HeatmapPanel> panels;
  for (const std::string& b : builds)
    for (const std::string& t : tests) {
      const Bvh8 bvh = build_bvh8(scene.mesh, build_config(t, b));
      for (Kernel k : kernels) {
        std::vector<RayCost> cost(rays.size());
        lab::TraceResults res(rays.size());
        lab::trace_all(k, bvh, soa, file->shadow, res, cost.data());
        std::string label = kernel_name(k);
        if (tests.size() > 1 || t != "watertight") label += " " + t;
        if (builds.size() > 1 || b != "object") label += " " + b;
        panels.push_back({label, lab::cost_image(cap.width, cap.height, px, cost)});
      }
    }
  float ns = a.node_scale, ts = a.tri_scale;
  const lab::Canvas fig = lab::heatmap_figure(panels, ns, ts);
  lab::write_png(a.out, fig);
  if (!a.exr.empty()) lab::write_cost_exr(a.exr, panels);
  std::printf("heatmap %s (%zu rays of %s): node-visit scale 0..%g, triangle-test scale 0..%g -> %s\n", a.kind.c_str(),
              rays.size(), a.capture.c_str(), double(ns), double(ts), a.out.c_str());
  return 0;
}

}  // namespace rs::cli
