# The component runtime: component API, ports, transport, executor, plugin loader, graph model,
# clock, logging (ambidex_framework, Ambidex::framework), and the DDS system-test library
# (testing/, Ambidex::testing). Each concept folder adds its own sources with target_sources()
# in its CMakeLists.txt. The runtime links no robotics library.
add_library(ambidex_framework SHARED)
set_target_properties(ambidex_framework PROPERTIES EXPORT_NAME framework OUTPUT_NAME ambidex_framework)
add_library(Ambidex::framework ALIAS ambidex_framework)
target_include_directories(ambidex_framework PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ambidex>)
target_compile_options(ambidex_framework PRIVATE ${AMBIDEX_WARNINGS})
target_link_libraries(ambidex_framework PUBLIC fmt::fmt spdlog::spdlog Threads::Threads)

foreach(dir component transport executor plugin graph security clock testing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
