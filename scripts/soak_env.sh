# Sourced by scripts/test.sh and scripts/flake_hunt.sh (ROOT set to the repository root): the sanitizer
# options of stages 2 and 3, and the service soak as both run it.
# ASan + UBSan: fontconfig (cairo's text) keeps its caches until exit; tests/lsan.supp matches only its
# allocations. Fast DDS's teardown has a new/delete size mismatch (not bigha's).
ASAN_ENV=(ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
          "LSAN_OPTIONS=suppressions=$ROOT/tests/lsan.supp:print_suppressions=0")
# TSan for the soak: the suppressions of tests/soak/tsan.supp (Fast DDS 2.9.1's own reports, each named
# there); every report is counted, and any makes the soak fail.
TSAN_SOAK_ENV=("TSAN_OPTIONS=suppressions=$ROOT/tests/soak/tsan.supp halt_on_error=0 second_deadlock_stack=1 report_signal_unsafe=0")
# The service soak against one sanitizer build's bighad (the soak client is instrumented too). A sanitizer
# report fails it: the soak scans the daemon's log and checks its exit status.
san_soak() {  # build dir, DDS domain, seconds, clients
  BIGHA_DOMAIN_ID=$2 "$ROOT/$1/tests/soak/bigha-soak" --duration "$3" --clients "$4" --warmup "$(($3 / 2))" \
    --max-rss-growth 1000
}
