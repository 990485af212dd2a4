# Installation and the CMake package config, so that a plugin developer outside this repository
# writes
#   find_package(Ambidex REQUIRED)
#   ambidex_add_plugin(NAME my_plugin SOURCES ...)        # or: target_link_libraries(x Ambidex::framework)
# Layout under the prefix:
#   include/ambidex/framework/...      the framework headers, repo-relative paths kept
#   lib/libambidex_framework.so        Ambidex::framework (and Ambidex::testing)
#   lib/ambidex/plugins/*.so           plugins (found there by the loader, relative to the library)
#   bin/ambidex                        the command line
#   lib/cmake/Ambidex/                 AmbidexConfig.cmake, targets, AmbidexPlugin.cmake,
#                                      AmbidexTesting.cmake
#   share/ambidex/dds/loopback.xml     the DDS configuration for tests (Ambidex_TEST_DDS_CONFIG)
# When the planning core is built, the package also exports Ambidex::planning (and the libraries
# it links publicly: model, scene, collision) with the headers a planner plugin compiles against:
#   include/ambidex/components/motion_planning/*.hpp   the C-space, termination, path, validity
#   include/ambidex/plugins/planners/{planner,register_planners}.hpp   the planner plugin API
# so that an outside planner plugin is `ambidex_add_plugin(NAME p SOURCES ... DEPS Ambidex::planning)`.
include(CMakePackageConfigHelpers)

set(AMBIDEX_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Ambidex)
set(AMBIDEX_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/ambidex)
# The include root of the installed headers and IDL files (framework/msgs/*.idl).
set(AMBIDEX_IDL_INSTALL_DIR ${CMAKE_INSTALL_INCLUDEDIR}/ambidex)

# Installed binaries find the installed library wherever the prefix is moved to.
set_target_properties(ambidex_framework PROPERTIES INSTALL_RPATH "$ORIGIN")
set_target_properties(ambidex PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS ambidex_framework EXPORT AmbidexTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex)
# The system-test library (installed by framework/runtime/testing) is part of the package too.
set_target_properties(ambidex_testing PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS ambidex_testing EXPORT AmbidexTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The command line, exported as Ambidex::ambidex (Ambidex::testing finds it at ../bin/ambidex).
install(TARGETS ambidex EXPORT AmbidexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/tests/dds/loopback.xml
  DESTINATION ${AMBIDEX_DATA_INSTALL_DIR}/dds)

# ambidex_public_closure(<out> <target>...): the targets and every ambidex_* library they link
# PUBLICly (INTERFACE_LINK_LIBRARIES), transitively: what an exported target drags into the
# export set (CMake refuses to export a target whose public dependency is not exported).
function(ambidex_public_closure out)
  set(todo ${ARGN})
  set(seen "")
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    list(APPEND seen ${t})
    get_target_property(deps ${t} INTERFACE_LINK_LIBRARIES)
    foreach(d ${deps})
      if(d MATCHES "^(Ambidex::|ambidex_)")
        list(APPEND todo ${d})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# The planning core for outside planner plugins (plugins/planners/planner.hpp needs it).
set(AMBIDEX_EXPORTS_PLANNING ON)
set(ambidex_exported ambidex_framework ambidex_testing)
ambidex_public_closure(planning_closure ambidex_planning)
list(REMOVE_ITEM planning_closure ambidex_framework)
foreach(lib ${planning_closure})
  set_target_properties(${lib} PROPERTIES INSTALL_RPATH "$ORIGIN")
  install(TARGETS ${lib} EXPORT AmbidexTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
list(APPEND ambidex_exported ${planning_closure})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/components/motion_planning/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/components/motion_planning
  FILES_MATCHING PATTERN "*.hpp" PATTERN "component" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/plugins/planners/planner.hpp
  ${PROJECT_SOURCE_DIR}/plugins/planners/register_planners.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/plugins/planners)

# Every other shared project library (ambidex_*: the ones the `ambidex` tool links and their
# dependencies). They are not part of the exported package; they are installed so that the
# installed tool runs.
function(ambidex_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    ambidex_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
ambidex_collect_targets(${PROJECT_SOURCE_DIR} ambidex_all_targets)
foreach(lib ${ambidex_all_targets})
  if(lib MATCHES "^ambidex_" AND NOT lib IN_LIST ambidex_exported)
    get_target_property(lib_type ${lib} TYPE)
    if(lib_type STREQUAL "SHARED_LIBRARY")
      set_target_properties(${lib} PROPERTIES INSTALL_RPATH "$ORIGIN")
      install(TARGETS ${lib} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    endif()
  endif()
endforeach()

# Every header of the framework, at its repo-relative path (framework/msgs adds the generated
# message headers itself).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/framework/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/framework
  FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
if(EXISTS ${PROJECT_BINARY_DIR}/generated)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/generated/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
endif()

install(EXPORT AmbidexTargets NAMESPACE Ambidex:: DESTINATION ${AMBIDEX_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/AmbidexConfig.cmake.in
  ${PROJECT_BINARY_DIR}/AmbidexConfig.cmake
  INSTALL_DESTINATION ${AMBIDEX_CMAKE_INSTALL_DIR}
  PATH_VARS AMBIDEX_PLUGIN_INSTALL_DIR AMBIDEX_DATA_INSTALL_DIR AMBIDEX_IDL_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/AmbidexConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/AmbidexConfig.cmake
  ${PROJECT_BINARY_DIR}/AmbidexConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/AmbidexPlugin.cmake
  ${PROJECT_SOURCE_DIR}/cmake/AmbidexMessages.cmake
  ${PROJECT_SOURCE_DIR}/cmake/AmbidexTesting.cmake
  DESTINATION ${AMBIDEX_CMAKE_INSTALL_DIR})
