ambidex_test(NAME model_test
  SOURCES kinematic_tree_test.cpp armar3_model_test.cpp end_effector_set_test.cpp
  DEPS ambidex_model tinyxml2::tinyxml2)
