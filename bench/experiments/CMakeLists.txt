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

# CI smoke test: the first 10 problems of every system, small budgets, then a completeness check.
add_test(NAME experiments_smoke
         COMMAND ${CMAKE_COMMAND}
           -DRUNNER=$<TARGET_FILE:bigha-experiments>
           -DSTUDY=${CMAKE_CURRENT_SOURCE_DIR}/studies/smoke.pbtxt
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_results.jsonl
           -DDATA_DIR=${BIGHA_DATA_DIR}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
set_tests_properties(experiments_smoke PROPERTIES LABELS experiments TIMEOUT 60)
