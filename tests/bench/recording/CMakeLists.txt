# MCAP writing and reading throughput per compression, on joint-state-sized messages.
# Run: build/tests/bench/recording/mcap_bench --benchmark_repetitions=10 \
#        --benchmark_report_aggregates_only=true
ambidex_benchmark(NAME mcap_bench SOURCES mcap_bench.cpp DEPS ambidex_mcap)
