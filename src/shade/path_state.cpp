#include "shade/path_state.h"

namespace rs {

void PathBuffers::resize(size_t n) {
  for (int c = 0; c < 3; ++c) {
    throughput[c].resize(n);
    radiance[c].resize(n);
  }
  prev_pdf.resize(n);
  env_pdf.resize(n);
  pixel.resize(n);
  sample.resize(n);
  bounce.resize(n);
}

PathStateSoA PathBuffers::view() {
  PathStateSoA v;
  for (int c = 0; c < 3; ++c) {
    v.throughput[c] = throughput[c].data();
    v.radiance[c] = radiance[c].data();
  }
  v.pixel = pixel.data();
  v.sample = sample.data();
  v.bounce = bounce.data();
  v.prev_pdf = prev_pdf.data();
  v.env_pdf = env_pdf.data();
  return v;
}

void RayHitBuffers::resize(size_t n) {
  for (int c = 0; c < 3; ++c) {
    org[c].resize(n);
    dir[c].resize(n);
  }
  t.resize(n);
  u.resize(n);
  v.resize(n);
  prim.resize(n);
  path.resize(n);
}

RayHitSoA RayHitBuffers::view() const {
  RayHitSoA r;
  for (int c = 0; c < 3; ++c) {
    r.org[c] = org[c].data();
    r.dir[c] = dir[c].data();
  }
  r.t = t.data();
  r.u = u.data();
  r.v = v.data();
  r.prim = prim.data();
  r.path = path.data();
  return r;
}

void ShadeOutBuffers::resize(size_t n) {
  const size_t cap = n + compress_slack;
  for (int c = 0; c < 3; ++c) {
    ext_org[c].resize(cap);
    ext_dir[c].resize(cap);
    sh_org[c].resize(cap);
    sh_dir[c].resize(cap);
    sh_contrib[c].resize(cap);
    out.ext.org[c] = ext_org[c].data();
    out.ext.dir[c] = ext_dir[c].data();
    out.shadow.org[c] = sh_org[c].data();
    out.shadow.dir[c] = sh_dir[c].data();
    out.shadow.contrib[c] = sh_contrib[c].data();
  }
  ext_path.resize(cap);
  sh_tfar.resize(cap);
  sh_path.resize(cap);
  fin_path.resize(cap);
  out.ext.path = ext_path.data();
  out.shadow.tfar = sh_tfar.data();
  out.shadow.path = sh_path.data();
  out.finished.path = fin_path.data();
  out.ext.capacity = out.shadow.capacity = out.finished.capacity = cap;
  clear();
}

}  // namespace rs
