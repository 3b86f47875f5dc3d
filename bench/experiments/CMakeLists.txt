# bigha-experiments: the paper's experiments (study description in protobuf text format, problem
# sets in bench/problems, JSON Lines results, docs/RESULTS.md).
find_package(Protobuf 3.21 REQUIRED)
add_library(bigha_experiments_proto STATIC study.proto)
protobuf_generate(TARGET bigha_experiments_proto LANGUAGE cpp APPEND_PATH
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(bigha_experiments_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(bigha_experiments_proto PUBLIC protobuf::libprotobuf)

# JSON lines, progress / durations and the machine's description; also used by bench/closed_loop.
add_library(bigha_bench_support STATIC json_line.cpp machine_info.cpp progress.cpp problem_file.cpp)
target_link_libraries(bigha_bench_support PUBLIC nlohmann_json::nlohmann_json)
bigha_warnings(bigha_bench_support)

add_executable(bigha-experiments
  main.cpp study_loader.cpp study_data.cpp results_file.cpp
  run_one.cpp run_command.cpp sample_command.cpp)
target_link_libraries(bigha-experiments PRIVATE bigha_core bigha_experiments_proto bigha_bench_support bigha_cli_support
                                                Threads::Threads)
target_compile_definitions(bigha-experiments PRIVATE
  BIGHA_DEFAULT_DATA_DIR="${BIGHA_DATA_DIR}" BIGHA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET bigha_sst)
  target_link_libraries(bigha-experiments PRIVATE bigha_sst)
  target_compile_definitions(bigha-experiments PRIVATE BIGHA_EXPERIMENTS_SST=1)
endif()
bigha_warnings(bigha-experiments)

# The measures and figures are Python (scripts/plot_results.py) on Debian's numpy and matplotlib, so
# the system interpreter, not whatever python3 comes first on PATH.
find_program(BIGHA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)

# CI smoke test: the first 5 problems of every system in both near-meet modes, small budgets, a
# completeness check, then the measures, every figure and the H1-H5 table from the results.
add_test(NAME experiments_smoke
         COMMAND ${CMAKE_COMMAND}
           -DRUNNER=$<TARGET_FILE:bigha-experiments>
           -DSTUDY=${CMAKE_CURRENT_SOURCE_DIR}/studies/smoke.pbtxt
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_results.jsonl
           -DDATA_DIR=${BIGHA_DATA_DIR}
           -DPYTHON=${BIGHA_SYSTEM_PYTHON}
           -DPLOT=${CMAKE_SOURCE_DIR}/scripts/plot_results.py
           -DMISSIONS=${CMAKE_CURRENT_SOURCE_DIR}/smoke_missions.jsonl
           -DFIGURES=${CMAKE_CURRENT_BINARY_DIR}/smoke_figures
           -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
set_tests_properties(experiments_smoke PROPERTIES LABELS experiments TIMEOUT 90)

# The paper's definitions on hand-computed cases (scripts/results_measures.py).
add_test(NAME results_measures COMMAND ${BIGHA_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/test_results_measures.py)
set_tests_properties(results_measures PROPERTIES LABELS experiments TIMEOUT 30)

# Result lines name the near-meet mode only for the planners it changes: the loader refuses the rest.
add_test(NAME experiments_rejects_mode_on_forward
         COMMAND bigha-experiments check --study ${CMAKE_CURRENT_SOURCE_DIR}/testdata/near_meet_on_forward.pbtxt
                 --results /dev/null)
set_tests_properties(experiments_rejects_mode_on_forward PROPERTIES LABELS experiments TIMEOUT 10
                     PASS_REGULAR_EXPRESSION "forward_Hinf': 'near_meet' applies only to BI_IGHA and IGHA_BACKWARD")

# A planner's heuristic is "model" or "obstacle"; anything else is refused before running.
add_test(NAME experiments_rejects_bad_heuristic
         COMMAND bigha-experiments check --study ${CMAKE_CURRENT_SOURCE_DIR}/testdata/bad_heuristic.pbtxt
                 --results /dev/null)
set_tests_properties(experiments_rejects_bad_heuristic PROPERTIES LABELS experiments TIMEOUT 10
                     PASS_REGULAR_EXPRESSION "forward_Hinf': 'heuristic' must be \"model\" or \"obstacle\"")

# Every state a paper-mode bridge puts on a path is valid (testdata/paper_bridge_r3.pbtxt says which
# problem once failed): run problems 0-5, then check refuses any invalid solution.
add_test(NAME experiments_paper_bridge_states_valid
         COMMAND sh -c "$<TARGET_FILE:bigha-experiments> run --study ${CMAKE_CURRENT_SOURCE_DIR}/testdata/paper_bridge_r3.pbtxt --out ${CMAKE_CURRENT_BINARY_DIR}/paper_bridge.jsonl --fresh --max-problems 6 --data-dir ${BIGHA_DATA_DIR} && $<TARGET_FILE:bigha-experiments> check --study ${CMAKE_CURRENT_SOURCE_DIR}/testdata/paper_bridge_r3.pbtxt --results ${CMAKE_CURRENT_BINARY_DIR}/paper_bridge.jsonl --max-problems 6")
set_tests_properties(experiments_paper_bridge_states_valid PROPERTIES LABELS experiments TIMEOUT 60)
