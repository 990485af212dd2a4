# IDL messages, compiled by idlc (C backend) into framework/msgs/<file>.{h,c} under this binary
# dir. The generated C sources are compiled into ambidex_framework (PRIVATE, so that a plugin
# linking Ambidex::framework gets the descriptors from the shared library instead of a second
# copy); the generated headers are public (#include "framework/msgs/messages.hpp").
set(ambidex_idl_files
  ${CMAKE_CURRENT_SOURCE_DIR}/common.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/joints.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/perception.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/planning.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/execution.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/generic.idl)
idlc_generate(TARGET ambidex_msgs_idl
  FILES ${ambidex_idl_files}
  BASE_DIR ${PROJECT_SOURCE_DIR}
  INCLUDES ${PROJECT_SOURCE_DIR}
  WARNINGS no-implicit-extensibility)
target_link_libraries(ambidex_framework PRIVATE ambidex_msgs_idl)

# The IDL texts themselves, for the schemas of recordings (idl_schema.hpp).
set(AMBIDEX_IDL_ENTRIES "")
foreach(idl ${ambidex_idl_files})
  file(READ ${idl} idl_text)
  file(RELATIVE_PATH idl_path ${PROJECT_SOURCE_DIR} ${idl})
  string(APPEND AMBIDEX_IDL_ENTRIES "    {\"${idl_path}\", R\"ambidex_idl(${idl_text})ambidex_idl\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl})
endforeach()
configure_file(idl_sources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_sources.cpp @ONLY)

target_sources(ambidex_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codec.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cdr.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/idl_schema.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_sources.cpp)
target_link_libraries(ambidex_framework PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(ambidex_framework PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(ambidex_framework PUBLIC CycloneDDS::ddsc)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/framework/msgs/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/framework/msgs FILES_MATCHING PATTERN "*.h")
install(FILES ${ambidex_idl_files} messages.hpp codec.hpp cdr.hpp idl_schema.hpp pose_conversion.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/framework/msgs)
