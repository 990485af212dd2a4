# Port round trip through two components vs raw Cyclone DDS, same process, same run.
# Run: CYCLONEDDS_URI=file://<repo>/tests/dds/loopback.xml build/tests/bench/framework/port_roundtrip_bench \
#        --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
# and compare each framework median with its raw peer's median from the same run.
ambidex_benchmark(NAME port_roundtrip_bench SOURCES port_roundtrip_bench.cpp DEPS ambidex_framework)
