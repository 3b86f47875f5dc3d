# bigha-soak: one bighad under N replanning clients, map updates, cancels and invalid requests
# (split like bench/closed_loop/: main.cpp parses the options, run.cpp runs the phases, one unit per
# class). CTest runs it for 30 s (label soak, DDS domain 190); hours by hand with --duration. The
# ThreadSanitizer and ASan+UBSan runs are scripts/test.sh (stages 2 and 3).
add_executable(bigha-soak main.cpp run.cpp load.cpp monitor.cpp soak_options.cpp verdicts.cpp)
target_link_libraries(bigha-soak PRIVATE bigha_client bigha_idl bigha_core bigha_child_daemon bigha_cli_support
                                         Threads::Threads)
target_compile_definitions(bigha-soak PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>")
add_dependencies(bigha-soak bighad)
bigha_warnings(bigha-soak)

# RSS growth: the daemon's RSS swings by +-8% within seconds under this load (measured series: 93 to
# 106 MB after warm-up, no trend); one 30 s run under ctest -j2 measured 11.9% growth and a rerun
# passed, so the 30 s run allows 20% (it still catches a leak faster than about 0.7 MB/s); hour-long
# runs by hand keep the default 5%.
add_test(NAME soak.bighad_30s COMMAND bigha-soak --duration 30 --max-rss-growth 20)
set_tests_properties(soak.bighad_30s PROPERTIES
  ENVIRONMENT "BIGHA_DOMAIN_ID=190;SKIP_DEFAULT_XML_FILE=1"
  LABELS soak
  TIMEOUT 150
  RUN_SERIAL TRUE)
