# The framework, one folder per layer:
#   common/    error types and check macros (header-only), the base every layer may use
#   runtime/   the component runtime: Ambidex::framework, the one library a plugin links
#   msgs/      the IDL messages and their codecs, compiled into Ambidex::framework
# followed by the DDS-free libraries the algorithms share (model, scene, collision).
add_subdirectory(runtime)
add_subdirectory(msgs)

# DDS-free libraries: kinematics (model), scene files (scene), collision checking (collision, and
# its sphere-model backend sphere_collision).
foreach(dir geometry model scene collision sphere_collision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
