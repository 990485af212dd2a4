# ctest script (cmake -P): installs the Ambidex build into a fresh temporary prefix, builds
# plugins/example as an OUTSIDE project against it (find_package(Ambidex), no access to the
# repository's framework headers), and checks that the installed `ambidex` loads that plugin
# and the installed one, and validates the example graph. Then the same for an outside PLANNER
# plugin (tests/unit/graph/outside_planner, linking Ambidex::planning): the installed `ambidex`
# lists its planner and plans with it (`ambidex plan --planner acme::via_point`).
# Then the outside developer's path on the installed prefix alone: a plugin without the
# registration macro fails to link; `ambidex plugin new` writes a project that configures, builds
# and passes its system test, and the installed `ambidex demo` lifts from its share/ambidex data,
# with the Ambidex build and source trees hidden.
#   -DBUILD_DIR=... -DSOURCE_DIR=... [-DWORK_DIR=...: default a fresh folder under $TMPDIR]
foreach(v BUILD_DIR SOURCE_DIR)
  if(NOT ${v})
    message(FATAL_ERROR "install_test: ${v} is not set")
  endif()
endforeach()
if(NOT WORK_DIR)
  # Outside both trees, so that hiding them hides nothing the outside project needs.
  set(tmp $ENV{TMPDIR})
  if(NOT tmp)
    set(tmp /tmp)
  endif()
  string(RANDOM LENGTH 10 suffix)
  set(WORK_DIR ${tmp}/ambidex-install-test-${suffix})
endif()
# Nothing of the developer's environment may help the installed tree.
foreach(v AMBIDEX_PLUGIN_PATH AMBIDEX_EXE AMBIDEX_TEST_GRAPH_DIR CYCLONEDDS_URI)
  unset(ENV{${v}})
endforeach()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(outside ${WORK_DIR}/outside)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
  set(last_stdout "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/ambidex/framework/runtime/plugin/register.hpp include/ambidex/framework/runtime/component/component.hpp
    lib/cmake/Ambidex/AmbidexConfig.cmake lib/cmake/Ambidex/AmbidexPlugin.cmake bin/ambidex
    lib/libambidex_framework.so lib/ambidex/plugins/libambidex_example.so)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install_test: ${prefix}/${f} was not installed")
  endif()
endforeach()

run("configure the outside project" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/plugins/example -B ${outside}
  -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/plugin_prefix)
run("build the outside project" ${CMAKE_COMMAND} --build ${outside})
# An outside build must not use the repository's headers.
function(check_no_repo_include build_dir)
  file(READ ${build_dir}/build.ninja ninja_text)
  string(FIND "${ninja_text}" "-I${SOURCE_DIR} " repo_include)
  string(FIND "${ninja_text}" "-isystem ${SOURCE_DIR} " repo_system_include)
  if(NOT repo_include EQUAL -1 OR NOT repo_system_include EQUAL -1)
    message(FATAL_ERROR "install_test: the outside build in ${build_dir} includes the repository root")
  endif()
endfunction()
check_no_repo_include(${outside})
if(NOT EXISTS ${outside}/libambidex_example.so)
  message(FATAL_ERROR "install_test: the outside build made no libambidex_example.so")
endif()
# Hidden visibility: the entry point is the only exported function.
find_program(NM nm)
if(NM)
  run("nm" ${NM} -D --defined-only ${outside}/libambidex_example.so)
  string(REGEX MATCHALL "[0-9a-f]+ T [^\n]+" exported "${last_output}")
  if(NOT exported STREQUAL "0000000000000000 T ambidex_plugin_v2" AND NOT "${exported}" MATCHES "^[0-9a-f]+ T ambidex_plugin_v2$")
    message(FATAL_ERROR "install_test: the plugin exports more than its entry point: ${exported}")
  endif()
endif()
run("install the outside plugin" ${CMAKE_COMMAND} --install ${outside})
if(NOT EXISTS ${WORK_DIR}/plugin_prefix/lib/ambidex/plugins/libambidex_example.so)
  message(FATAL_ERROR "install_test: the outside plugin was not installed into lib/ambidex/plugins")
endif()

# The installed tool with the outside-built plugin first on the path.
set(ENV{AMBIDEX_PLUGIN_PATH} ${outside})
run("ambidex plugins (outside plugin)" ${prefix}/bin/ambidex plugins --json)
string(FIND "${last_output}" "\"file\": \"${outside}/libambidex_example.so\"" found)
if(found EQUAL -1)
  message(FATAL_ERROR "install_test: ambidex did not load the outside-built plugin:\n${last_output}")
endif()
string(FIND "${last_output}" "\"type\": \"example::Talker\"" found)
if(found EQUAL -1)
  message(FATAL_ERROR "install_test: example::Talker missing:\n${last_output}")
endif()

# Without AMBIDEX_PLUGIN_PATH the installed tool finds the installed plugins by itself.
set(ENV{AMBIDEX_PLUGIN_PATH} "")
run("ambidex plugins (installed)" ${prefix}/bin/ambidex plugins --json)
string(FIND "${last_output}" "\"file\": \"${prefix}/lib/ambidex/plugins/libambidex_example.so\"" found)
if(found EQUAL -1)
  message(FATAL_ERROR "install_test: the installed tool did not find the installed plugin:\n${last_output}")
endif()
run("ambidex graph validate" ${prefix}/bin/ambidex graph validate ${SOURCE_DIR}/scenes/example.xml)

# ---- an outside planner plugin against the installed planner API ----
if(EXISTS ${BUILD_DIR}/plugins/libambidex_planners.so)
  set(planner_outside ${WORK_DIR}/outside_planner)
  foreach(f include/ambidex/plugins/planners/planner.hpp
      include/ambidex/plugins/planners/register_planners.hpp
      include/ambidex/components/motion_planning/termination_condition.hpp
      include/ambidex/framework/runtime/plugin/planner_abi.hpp
      lib/libambidex_planning.so lib/ambidex/plugins/libambidex_planners.so)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "install_test: ${prefix}/${f} was not installed")
    endif()
  endforeach()
  run("configure the outside planner project" ${CMAKE_COMMAND}
    -S ${SOURCE_DIR}/tests/unit/graph/outside_planner -B ${planner_outside} -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DPLANNER_SOURCE=${SOURCE_DIR}/tests/unit/planners/test_plugins/via_point_planner.cpp)
  run("build the outside planner project" ${CMAKE_COMMAND} --build ${planner_outside})
  check_no_repo_include(${planner_outside})
  set(planner_so ${planner_outside}/libacme_planners.so)
  if(NOT EXISTS ${planner_so})
    message(FATAL_ERROR "install_test: the outside planner build made no libacme_planners.so")
  endif()
  if(NM)
    run("nm" ${NM} -D --defined-only ${planner_so})
    string(REGEX MATCHALL "[0-9a-f]+ T [^\n]+" exported "${last_output}")
    string(REGEX REPLACE "[0-9a-f]+ T " "" exported_names "${exported}")
    list(SORT exported_names)
    if(NOT exported_names STREQUAL "ambidex_planners_v2;ambidex_plugin_v2")
      message(FATAL_ERROR "install_test: the planner plugin exports more than its two entry points: ${exported}")
    endif()
  endif()
  set(ENV{AMBIDEX_PLUGIN_PATH} ${planner_outside})
  run("ambidex plugins (outside planner)" ${prefix}/bin/ambidex plugins --json)
  string(JSON n_planners LENGTH "${last_stdout}" planners)
  set(found_planner OFF)
  math(EXPR last_planner "${n_planners} - 1")
  foreach(i RANGE ${last_planner})
    string(JSON name GET "${last_stdout}" planners ${i} name)
    if(name STREQUAL "acme::via_point")
      set(found_planner ON)
    endif()
  endforeach()
  if(NOT found_planner)
    message(FATAL_ERROR "install_test: the installed ambidex does not list acme::via_point:\n${last_output}")
  endif()
  run("ambidex plan --planner acme::via_point" ${prefix}/bin/ambidex plan
    ${SOURCE_DIR}/scenes/kitchen.yaml --json --eef left --planner acme::via_point
    --goal shoulder_1_left=-0.5 upperarm_left=-0.3 --seed 2)
  string(JSON planner GET "${last_stdout}" planner)
  string(JSON success GET "${last_stdout}" success)
  string(JSON n_waypoints LENGTH "${last_stdout}" path)
  if(NOT planner STREQUAL "acme::via_point" OR NOT success OR n_waypoints LESS 2)
    message(FATAL_ERROR "install_test: planning with the outside planner failed:\n${last_output}")
  endif()
  set(ENV{AMBIDEX_PLUGIN_PATH} "")
endif()

# ---- a plugin without AMBIDEX_REGISTER_PLUGIN does not link ----
set(no_macro ${WORK_DIR}/no_macro)
file(WRITE ${no_macro}/CMakeLists.txt "cmake_minimum_required(VERSION 3.22)
project(no_macro LANGUAGES C CXX)
find_package(Ambidex REQUIRED)
ambidex_add_plugin(NAME no_macro SOURCES no_macro.cpp)
")
file(WRITE ${no_macro}/no_macro.cpp "int no_macro_answer() { return 42; }\n")
run("configure the plugin without the macro" ${CMAKE_COMMAND} -S ${no_macro} -B ${no_macro}/build
  -G Ninja -DCMAKE_PREFIX_PATH=${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --build ${no_macro}/build RESULT_VARIABLE rc
  OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "ambidex_plugin_v2")
  message(FATAL_ERROR "install_test: a plugin without the registration macro linked (${rc}):\n${out}${err}")
endif()

# ---- `ambidex plugin new`: built and tested against the installed prefix alone ----
set(scaffold ${WORK_DIR}/gain)
run("ambidex plugin new" ${prefix}/bin/ambidex plugin new gain --dir ${scaffold})
run("configure the scaffold" ${CMAKE_COMMAND} -S ${scaffold} -B ${scaffold}/build -G Ninja
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run("build the scaffold" ${CMAKE_COMMAND} --build ${scaffold}/build)
check_no_repo_include(${scaffold}/build)
get_filename_component(cmake_bin ${CMAKE_COMMAND} DIRECTORY)
set(ctest_cmd ${cmake_bin}/ctest --test-dir ${scaffold}/build --output-on-failure)
# Where a private mount namespace is allowed, an empty folder is mounted over the Ambidex build
# and source trees while the scaffold's tests run: as if both had been moved away.
set(hidden OFF)
find_program(UNSHARE unshare)
if(UNSHARE)
  execute_process(COMMAND ${UNSHARE} -m true RESULT_VARIABLE can_unshare OUTPUT_QUIET ERROR_QUIET)
  if(can_unshare EQUAL 0)
    file(MAKE_DIRECTORY ${WORK_DIR}/empty)
    list(JOIN ctest_cmd " " ctest_line)
    run("the scaffold's tests, the Ambidex trees hidden" ${UNSHARE} -m sh -c
      "mount --bind ${WORK_DIR}/empty ${BUILD_DIR} && mount --bind ${WORK_DIR}/empty ${SOURCE_DIR} && test ! -e ${SOURCE_DIR}/CMakeLists.txt && exec ${ctest_line}")
    set(hidden ON)
  endif()
endif()
if(NOT hidden)
  message(STATUS "install_test: no private mount namespace here; the scaffold's tests run with the Ambidex trees in place")
  run("the scaffold's tests" ${ctest_cmd})
endif()
if(NOT last_output MATCHES "100% tests passed" OR NOT last_output MATCHES "ScalesEveryCounterByTheGain")
  message(FATAL_ERROR "install_test: the scaffold's system test did not pass:\n${last_output}")
endif()

# ---- the installed tool's own data: `ambidex demo` from share/ambidex, the trees hidden ----
set(demo_cmd "cd ${WORK_DIR} && exec ${prefix}/bin/ambidex demo --no-report --seed 1")
if(hidden)
  run("ambidex demo from the prefix, the Ambidex trees hidden" ${UNSHARE} -m sh -c
    "mount --bind ${WORK_DIR}/empty ${BUILD_DIR} && mount --bind ${WORK_DIR}/empty ${SOURCE_DIR} && ${demo_cmd}")
else()
  run("ambidex demo from the prefix" sh -c "${demo_cmd}")
endif()
if(NOT last_output MATCHES "object lifted +yes")
  message(FATAL_ERROR "install_test: the installed demo did not lift:\n${last_output}")
endif()

file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "install_test: ok")
