#The process runtime : executor thread over a DDS waitset, TBB arena for long work.
target_sources(ambidex_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} / runtime.cpp)
    target_link_libraries(ambidex_framework PUBLIC TBB::tbb)
