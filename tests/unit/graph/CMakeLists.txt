# Graph and plugin tests. The test plugins (one per failure class of the loader, and a good one)
# are built into their own folder, NOT the build plugin folder, so `ambidex` never sees them.
include(AmbidexPlugin)
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
set(test_plugins good not_a_plugin abi_mismatch future_abi v1_only wrong_fingerprint undefined_symbol
  factory_throws duplicate_type)
foreach(p ${test_plugins})
  set(no_entry "")
  if(p MATCHES "^(not_a_plugin|future_abi|v1_only)$")
    set(no_entry NO_ENTRY_POINT)  # what the loader refuses: no ambidex_plugin_v2
  endif()
  ambidex_add_plugin(NAME ${p} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_plugins/${p}.cpp
    OUTPUT_DIRECTORY ${test_plugin_dir} NO_INSTALL ${no_entry})
endforeach()
# Both hash tables, so that elf_symbols_test reads the symbol count from DT_HASH, too.
target_link_options(not_a_plugin PRIVATE -Wl,--hash-style=both)

# A plugin of the other libstdc++ string ABI, in its own folder (the loader's errors of the
# folder above are counted).
set(abi_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/abi_plugins)
ambidex_add_plugin(NAME string_abi SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/abi_plugins/string_abi.cpp
  OUTPUT_DIRECTORY ${abi_plugin_dir} NO_INSTALL)
target_compile_definitions(string_abi PRIVATE _GLIBCXX_USE_CXX11_ABI=0)

ambidex_test(NAME plugin_test SOURCES plugin_test.cpp DEPS ambidex_framework)
target_compile_definitions(plugin_test PRIVATE AMBIDEX_TEST_PLUGIN_DIR="${test_plugin_dir}"
  AMBIDEX_ABI_PLUGIN_DIR="${abi_plugin_dir}")
add_dependencies(plugin_test ${test_plugins} string_abi)

# The ELF dynamic symbol table reader (the loader's pre-dlopen check) on the test plugins, and
# on truncated / corrupted copies of the good one.
ambidex_test(NAME elf_symbols_test SOURCES elf_symbols_test.cpp DEPS ambidex_framework)
target_compile_definitions(elf_symbols_test PRIVATE AMBIDEX_TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(elf_symbols_test ${test_plugins})

# The pre-dlopen check of the program headers, on corrupt copies of the good plugin (each
# opened in a child process: a dlopen that crashes fails the test).
ambidex_test(NAME elf_segments_test SOURCES elf_segments_test.cpp DEPS ambidex_framework)
target_compile_definitions(elf_segments_test PRIVATE AMBIDEX_TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(elf_segments_test ${test_plugins})

ambidex_test(NAME graph_test SOURCES graph_loader_test.cpp graph_validator_test.cpp
  topic_warnings_test.cpp DEPS ambidex_framework)
target_compile_definitions(graph_test PRIVATE AMBIDEX_GRAPH_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/graphs")

# The shipped example graphs with the real example plugin, and the commands end to end.
ambidex_test(NAME graph_cli_test SOURCES graph_cli_test.cpp DEPS ambidex_framework)
target_compile_definitions(graph_cli_test PRIVATE AMBIDEX_GRAPH_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/graphs"
  AMBIDEX_TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(graph_cli_test ambidex ${test_plugins})
add_dependencies(graph_cli_test ambidex_example)

# cmake --install into a temporary prefix, then plugins/example, a planner plugin and the
# `ambidex plugin new` scaffold built as outside projects against it, the scaffold's system test
# run with the build and source trees hidden. Slow (CMake configures, small builds): label
# "install".
add_test(NAME ambidex_install_and_outside_plugin
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(ambidex_install_and_outside_plugin PROPERTIES LABELS "install;slow" TIMEOUT 240
  RUN_SERIAL TRUE)

# Plugins of their own message types (ambidex_add_messages), in their own folder: a good one and
# one that claims a framework type.
set(message_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/message_plugins)
ambidex_add_messages(TARGET acme_test_msgs IDL message_plugins/acme_msgs.idl
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/message_plugins)
ambidex_add_plugin(NAME acme_messages SOURCES message_plugins/acme_messages.cpp
  OUTPUT_DIRECTORY ${message_plugin_dir} NO_INSTALL DEPS acme_test_msgs)
ambidex_add_plugin(NAME message_clash SOURCES message_plugins/message_clash.cpp
  OUTPUT_DIRECTORY ${message_plugin_dir} NO_INSTALL)
ambidex_test(NAME message_plugin_test SOURCES message_plugin_test.cpp
  DEPS ambidex_framework ambidex_testing acme_test_msgs)
target_compile_definitions(message_plugin_test PRIVATE
  AMBIDEX_MESSAGE_PLUGIN_DIR="${message_plugin_dir}")
add_dependencies(message_plugin_test ambidex acme_messages message_clash)
