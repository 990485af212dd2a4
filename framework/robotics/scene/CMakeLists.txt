# Scene files (docs/scene-format.md): the loader and the in-memory model.
ambidex_library(NAME ambidex_scene SHARED EXPORT_NAME scene
  SOURCES scene.cpp scene_average.cpp scene_loader.cpp
  DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS yaml-cpp)
