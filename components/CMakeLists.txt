# Each component folder: a DDS-free library with the algorithms + a thin component adapter.
foreach(dir simulation motion_planning perception execution reactive grasp_task)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
