// Image textures computed in code for the builtin scenes (linear RGB, row 0 at the top).
#pragma once
#include "scene/texture.h"

namespace rs {

/// Square image of tiles x tiles ceramic tiles in two colours with dark grout lines.
Texture make_tile_texture(int size, int tiles);

/// width x height latitude-longitude style image: hue follows u, brightness v, with light
/// grid lines; shows UV mapping and orientation on a sphere.
Texture make_uv_grid_texture(int width, int height);

}  // namespace rs
