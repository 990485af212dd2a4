ambidex_test(NAME scene_loader_test SOURCES scene_loader_test.cpp DEPS ambidex_scene)
ambidex_test(NAME scene_average_test SOURCES scene_average_test.cpp DEPS ambidex_scene)
