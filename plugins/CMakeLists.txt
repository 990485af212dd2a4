# Plugins: shared libraries with one versioned C entry point each. They are written to
# ${AMBIDEX_BUILD_PLUGIN_DIR} so that `ambidex` in the build tree finds them.
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${plugin_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
