# The Simulation DDS component (thin adapter over Simulator and HandController) and its plugin.
# HandController and the scene -> Simulator setup (MakeSimulator) are DDS-free C++20 code of the
# parent folder, compiled into this library: the simulator library is C++17 (Simbody's headers).
ambidex_library(NAME ambidex_simulation_component SHARED EXPORT_NAME simulation_component
  SOURCES ../hand_controller.cpp ../scene_setup.cpp simulation_component.cpp
  DEPS ambidex_simulation ambidex_framework ambidex_scene ambidex_model)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_simulation_plugin SOURCES plugin.cpp DEPS ambidex_simulation_component)
