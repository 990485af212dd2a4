ambidex_test(NAME simulation_test
  SOURCES simulator_test.cpp sensors_test.cpp scene_contact_test.cpp armar3_simulation_test.cpp
  DEPS ambidex_simulation)
