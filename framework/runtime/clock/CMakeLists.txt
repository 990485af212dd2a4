target_sources(ambidex_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} / clock.cpp)
