# The graph model, its YAML and XML loaders and the one-pass validator.
target_sources(ambidex_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/graph_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/graph_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yaml_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/xml_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/graph_validator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/topic_warnings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/graph_builder.cpp)
target_link_libraries(ambidex_framework PRIVATE yaml-cpp tinyxml2::tinyxml2)
