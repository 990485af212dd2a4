# DDS-free libraries, one target each: the convex primitives (geometry, header-only), kinematics
# (model), scene files (scene), collision checking (collision, and its sphere-model backend
# sphere_collision). They use framework/common and nothing of the runtime.
# geometry is header-only and has no CMakeLists.txt.
foreach(dir model scene collision sphere_collision)
  add_subdirectory(${dir})
endforeach()
