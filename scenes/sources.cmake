# Builtin scene generators; compiled into rs_scene (see src/scene/CMakeLists.txt).
set(RS_BUILTIN_SCENE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/builtin.cpp)
