# The sanitizers' run-time options, sourced by `tools/scripts/test.sh --asan/--tsan` before the
# build (gtest_discover_tests runs the test binaries) and the tests; the child processes that
# the tests start inherit them. Source it from the repository root to rerun a binary by hand.
sanitizers_dir="$PWD/tests/sanitizers"
# A finding fails the process: ASan and UBSan stop at the first, TSan exits 66 after its reports.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$sanitizers_dir/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export TSAN_OPTIONS="suppressions=$sanitizers_dir/tsan.supp:print_suppressions=0:second_deadlock_stack=1"
