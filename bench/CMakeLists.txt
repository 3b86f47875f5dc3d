# Google Benchmark binaries (bench/bigha_bench), the experiment runner and the closed-loop simulator.
add_executable(bigha_bench bigha_bench.cpp model_bench.cpp)
target_link_libraries(bigha_bench PRIVATE bigha_core benchmark::benchmark)
# The model micro-benchmarks draw their maps and states as the model tests do.
target_include_directories(bigha_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(bigha_bench PRIVATE BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
bigha_warnings(bigha_bench)
# The obstacle-aware heuristic's build time and memory on the real maps (docs/RESULTS.md).
add_executable(bigha-obstacle-heuristic-bench obstacle_heuristic_bench.cpp)
target_link_libraries(bigha-obstacle-heuristic-bench PRIVATE bigha_core)
target_compile_definitions(bigha-obstacle-heuristic-bench PRIVATE BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
bigha_warnings(bigha-obstacle-heuristic-bench)
add_executable(bigha-bi-compare bi_compare.cpp bi_compare_rows.cpp)
target_link_libraries(bigha-bi-compare PRIVATE bigha_core bigha_cli_support)
bigha_warnings(bigha-bi-compare)
add_subdirectory(sst)
add_subdirectory(experiments)
# The closed-loop driving study needs the client library and a daemon to start.
if(TARGET bigha_client AND TARGET bighad AND TARGET bigha_child_daemon)
  add_subdirectory(closed_loop)
  # How often a live client is taken for dead while maps flood the host (participant leases).
  add_executable(bigha-lease-flood lease_flood.cpp)
  target_link_libraries(bigha-lease-flood PRIVATE bigha_client bigha_core bigha_child_daemon)
  target_compile_definitions(bigha-lease-flood PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>")
  add_dependencies(bigha-lease-flood bighad)
  bigha_warnings(bigha-lease-flood)
  # How soon a fresh client gets solution 0 of its first plan (issue 28).
  add_executable(bigha-fresh-clients fresh_clients.cpp)
  target_link_libraries(bigha-fresh-clients PRIVATE bigha_client bigha_core bigha_child_daemon bigha_cli_support)
  target_compile_definitions(bigha-fresh-clients PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>"
                                                         BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
  add_dependencies(bigha-fresh-clients bighad)
  bigha_warnings(bigha-fresh-clients)
endif()
