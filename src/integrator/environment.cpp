#include "integrator/environment.h"
#include <cmath>
#include "core/error.h"
#include "image/exr_io.h"
#include "shade/mis.h"

namespace rs {

Environment Environment::constant(Vec3 radiance) {
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(radiance[c]) || radiance[c] < 0.0f)
      throw InputError("environment radiance must be finite and non-negative");
  Environment e;
  e.light_ = EnvLight::constant(radiance);
  return e;
}

Environment Environment::from_exr(const std::string& path, float scale) {
  if (!std::isfinite(scale) || scale < 0.0f) throw InputError(path + ": --env-scale must be finite and non-negative");
  Film image = read_exr(path);
  if (image.width < 1 || image.height < 1) throw InputError(path + ": empty environment map");
  for (float v : image.rgb)
    if (!std::isfinite(v) || v < 0.0f) throw InputError(path + ": environment map has negative or non-finite pixels");
  return from_pixels(image.width, image.height, std::move(image.rgb), scale);
}

Environment Environment::from_pixels(int width, int height, std::vector<float> rgb, float scale) {
  Environment e;
  e.light_ = EnvLight(width, height, std::move(rgb), scale);
  return e;
}

Vec3 escaped_radiance(const Environment& env, const EnvLightView& nee, Vec3 d, float prev_pdf, float prev_env_pdf) {
  if (env.black()) return Vec3(0.0f);
  const float pdf_light = !(nee.select_prob > 0.0f) ? 0.0f
                          : nee.constant           ? prev_env_pdf
                                                   : nee.select_prob * env_pdf(nee, d);
  return env.radiance(d) * bsdf_sampled_weight<1>(prev_pdf, pdf_light);
}

}  // namespace rs
