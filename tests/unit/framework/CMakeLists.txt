# Runtime unit tests (component, transport, executor). Each DDS test takes its own domain id
# (transport::DomainLease) and runs on loopback (CYCLONEDDS_URI set by ambidex_test).
ambidex_test(NAME component_params_test SOURCES component_params_test.cpp
  DEPS ambidex_framework ambidex_example_components)
ambidex_test(NAME component_lifecycle_test SOURCES component_lifecycle_test.cpp
  DEPS ambidex_framework)
ambidex_test(NAME runtime_pubsub_test SOURCES runtime_pubsub_test.cpp
  DEPS ambidex_framework ambidex_example_components)
ambidex_test(NAME runtime_executor_test SOURCES runtime_executor_test.cpp
  DEPS ambidex_framework)
ambidex_test(NAME runtime_msgs_codec_test SOURCES runtime_msgs_codec_test.cpp
  DEPS ambidex_framework nlohmann_json::nlohmann_json)
ambidex_test(NAME runtime_drain_test SOURCES runtime_drain_test.cpp
  DEPS ambidex_framework)
ambidex_test(NAME runtime_lockstep_test SOURCES runtime_lockstep_test.cpp
  DEPS ambidex_framework)
ambidex_test(NAME runtime_checked_reads_test SOURCES checked_reads_test.cpp
  DEPS ambidex_framework)
