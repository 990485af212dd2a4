# DDS-free libraries, one target each: the convex primitives (geometry, header-only), kinematics
# (model), scene files (scene), collision checking (collision, and its sphere-model backend
# sphere_collision). They use framework/common and nothing of the runtime.
foreach(dir geometry model scene collision sphere_collision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
