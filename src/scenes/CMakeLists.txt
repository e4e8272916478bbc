# The built-in procedural scenes and scene specs (a file path or builtin:NAME), one layer above
# the scene model: load_scene() resolves builtin names here and hands files to the scene loaders.
add_library(rs_scenes STATIC
  load_scene.cpp
  builtin.cpp
  cornell.cpp
  default_scene.cpp
  materials_scene.cpp
  mesh_builder.cpp
  procedural_textures.cpp)
target_link_libraries(rs_scenes PUBLIC rs_scene)
