# ambidex_reactive: the DDS-free reactive layer of section V-F (hand load model, compliance
# controller: wrist wrench -> compliant joint velocity offset / collision stop).
ambidex_library(NAME ambidex_reactive SHARED EXPORT_NAME reactive
  SOURCES
    command_history.cpp
    compliance_controller.cpp
    compliance_params.cpp
    hand_load.cpp
    servo_acceleration.cpp
    state_pairing.cpp
  DEPS ambidex_model Eigen3::Eigen fmt::fmt)

add_subdirectory(component)
