# The fault-injection plugin (faults::LossyJointStates), for fault tests of a graph.
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_faults_plugin SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/lossy_joint_states.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plugin.cpp)
