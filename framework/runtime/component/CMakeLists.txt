target_sources(ambidex_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/parameter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/port_spec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/component.cpp)
