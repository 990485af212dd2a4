# The only folder that calls dds_*: RAII entities, typed publishers/subscribers, QoS, waitset.
target_sources(ambidex_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cdr_completeness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cdr_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/entity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/participant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/qos.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/security_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/publisher.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/subscriber.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/waitset.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/write_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/discovery.cpp)
