# Builtin scene generators; compiled into rs_scene (see src/scene/CMakeLists.txt).
set(RS_BUILTIN_SCENE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/builtin.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cornell.cpp
  ${CMAKE_CURRENT_LIST_DIR}/default_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/materials_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_builder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/procedural_textures.cpp)
