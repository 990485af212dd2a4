# The plugin loader: the pre-dlopen checks of the file (elf_image): its program headers describe
# an image the dynamic loader can map (elf_segments), the entry points are in its ELF dynamic
# symbol table (elf_symbols); dlopen, the classified PluginError, the search path, the ComponentRegistry
# and the PlannerRegistry (optional ambidex_planners_v2 entry point).
target_sources(ambidex_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/elf_image.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/elf_segments.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/elf_symbols.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plugin_error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plugin_library.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plugin_search.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/component_registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/planner_registry.cpp)
target_link_libraries(ambidex_framework PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(ambidex_framework PRIVATE
  AMBIDEX_CONFIGURED_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${AMBIDEX_PLUGIN_INSTALL_DIR}"
  AMBIDEX_CONFIGURED_BINARY_DIR="${PROJECT_BINARY_DIR}"
  AMBIDEX_CONFIGURED_BUILD_PLUGIN_DIR="${AMBIDEX_BUILD_PLUGIN_DIR}")
# Plugins and applications built against Ambidex::framework compile as C++20 (the headers need it).
target_compile_features(ambidex_framework PUBLIC cxx_std_20)
