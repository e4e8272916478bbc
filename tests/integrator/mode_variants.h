// Render variants (mode, traversal, stream options) compared with single mode by several
// tests, each its own test case so that one the active ISA cannot run is a visible skip.
#pragma once
#include <algorithm>
#include <string>
#include <vector>
#include "integrator/render.h"
#include "simd/isa.h"
#include "traverse/traverse.h"

namespace rs::test {

/// The traversal kernel render() picks for s (as make_config in render.cpp does).
inline Kernel render_kernel(const RenderSettings& s) {
  const int w = s.simd_width ? s.simd_width : std::max(8, isa_width(active_isa()));
  switch (s.mode) {
    case RenderMode::single: return Kernel::single;
    case RenderMode::packet: return w == 16 ? Kernel::packet16 : Kernel::packet8;
    case RenderMode::stream: break;
  }
  return stream_traversal_kernel(s.traversal);
}

/// Why s cannot render under the active ISA (RS_FORCE_ISA), or "" when it can.
inline std::string why_unavailable(const std::string& variant, const RenderSettings& s) {
  const Kernel k = render_kernel(s);
  if (kernel_available(k, active_isa())) return "";
  return "variant " + variant + ": no " + kernel_name(k) + " traversal kernel for ISA " + isa_name(active_isa()) +
         " (RS_FORCE_ISA or the CPU)";
}

/// Settings `base` changed as the named variant says: "packet", "packet8", "stream" (the default
/// traversal), "stream_single",
/// "stream_drst", "stream_orst", "stream_no_regenerate", "stream_no_merge", "stream_no_merge_no_defer".
inline RenderSettings mode_variant(RenderSettings s, const std::string& v) {
  s.mode = v.rfind("packet", 0) == 0 ? RenderMode::packet : RenderMode::stream;
  if (v == "packet8") s.simd_width = 8;
  if (v == "stream_single") s.traversal = StreamTraversal::single;
  if (v == "stream_drst") s.traversal = StreamTraversal::drst;
  if (v == "stream_orst") s.traversal = StreamTraversal::orst;
  if (v == "stream_no_regenerate") s.regenerate = false;
  if (v.rfind("stream_no_merge", 0) == 0) s.merge_tails = false;
  if (v == "stream_no_merge_no_defer") s.defer_tails = false;
  return s;
}

}  // namespace rs::test
