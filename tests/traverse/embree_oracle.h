// Test/bench helper: an Embree 3 scene over the same triangles as a TriangleMesh (the oracle
// for the traversal kernels). Dropped triangles are left out and primIDs mapped back.
#pragma once
#include <embree3/rtcore.h>
#include <cstdint>
#include <stdexcept>
#include <vector>
#include "core/ray.h"
#include "scene/scene.h"

namespace rs::test {

class EmbreeScene {
 public:
  /// robust: RTC_SCENE_FLAG_ROBUST (Embree's watertight mode, the oracle); otherwise Embree's
  /// default fast kernels (the benchmark reference). device_config goes to rtcNewDevice, e.g.
  /// "isa=avx2" to force Embree's AVX2 kernels on an AVX-512 CPU.
  EmbreeScene(const TriangleMesh& mesh, bool robust, RTCBuildQuality quality = RTC_BUILD_QUALITY_MEDIUM,
              const char* device_config = nullptr) {
    device_ = rtcNewDevice(device_config);
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(scene_, quality);
    for (size_t i = 0; i < mesh.triangle_count(); ++i)
      if (mesh.valid[i]) prim_of_.push_back(uint32_t(i));
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(g, quality);
    float* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      v[3 * i] = mesh.positions[i].x;
      v[3 * i + 1] = mesh.positions[i].y;
      v[3 * i + 2] = mesh.positions[i].z;
    }
    uint32_t* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), prim_of_.size()));
    for (size_t k = 0; k < prim_of_.size(); ++k)
      for (int j = 0; j < 3; ++j) idx[3 * k + j] = mesh.indices[3 * prim_of_[k] + j];
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene_, g, 0);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene_);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return scene_; }
  /// Original triangle index of Embree primID k.
  uint32_t prim(uint32_t k) const { return prim_of_[k]; }

  static RTCRay to_rtc(const Ray& r) {
    RTCRay o;
    o.org_x = r.org.x; o.org_y = r.org.y; o.org_z = r.org.z; o.tnear = r.tnear;
    o.dir_x = r.dir.x; o.dir_y = r.dir.y; o.dir_z = r.dir.z; o.time = 0.0f;
    o.tfar = r.tfar; o.mask = 0xFFFFFFFFu; o.id = 0; o.flags = 0;
    return o;
  }

  Hit intersect(const Ray& r) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray = to_rtc(r);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return Hit{};
    return Hit{rh.ray.tfar, rh.hit.u, rh.hit.v, prim_of_[rh.hit.primID]};
  }

  bool occluded(const Ray& r) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray = to_rtc(r);
    rtcOccluded1(scene_, &ctx, &ray);
    return ray.tfar == -inf;
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<uint32_t> prim_of_;
};

}  // namespace rs::test
