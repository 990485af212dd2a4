# AMBIDEX_SANITIZE: the sanitizers every target of this build is compiled and linked with, as
# -fsanitize takes them ("address,undefined" or "thread"; empty: none). `tools/scripts/test.sh
# --asan/--tsan` configures build-asan/ and build-tsan/ with it. UBSan does not recover: its first
# finding aborts the process, so it fails the test. The suppressions (each with its reason) and
# the run-time options are in tests/sanitizers/.
set(AMBIDEX_SANITIZE "" CACHE STRING "Sanitizers (-fsanitize=...): empty, address,undefined or thread")
if(AMBIDEX_SANITIZE)
  if(NOT AMBIDEX_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "AMBIDEX_SANITIZE=${AMBIDEX_SANITIZE}: expected address,undefined or thread")
  endif()
  # GCC 12's -Wmaybe-uninitialized is wrong on instrumented code (std::function inside <regex>
  # "may be used uninitialized" at -O1); the normal build keeps the warning.
  add_compile_options(-fsanitize=${AMBIDEX_SANITIZE} -fno-omit-frame-pointer
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=${AMBIDEX_SANITIZE})
  if(AMBIDEX_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
