# Port round trip through two components vs raw Cyclone DDS, same process, same run.
# Run: CYCLONEDDS_URI=file://<repo>/tests/dds/loopback.xml build/tests/bench/framework/port_roundtrip_bench
ambidex_benchmark(NAME port_roundtrip_bench SOURCES port_roundtrip_bench.cpp DEPS ambidex_framework)
