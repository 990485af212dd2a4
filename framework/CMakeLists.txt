# The framework, one folder per layer:
#   common/    error types and check macros (header-only), the base every layer may use
#   runtime/   the component runtime: Ambidex::framework, the one library a plugin links
#   msgs/      the IDL messages and their codecs, compiled into Ambidex::framework
#   robotics/  the DDS-free libraries the algorithms share (geometry, model, scene, collision,
#              sphere_collision); they link no runtime library
#   conversions/  between the robotics models and the messages (ambidex_scene_message)
#   recording/ MCAP files (mcap/, DDS-free) and the recorder and player of DDS topics
add_subdirectory(runtime)
add_subdirectory(msgs)
add_subdirectory(robotics)
add_subdirectory(conversions)
add_subdirectory(recording)
