# bigha-closed-loop: the closed-loop driving study (docs/CLOSED_LOOP.md). The full study is run by
# hand; CTest runs its unit tests and a smoke mission (one short mission per planner, under 15 s).
add_library(bigha_closed_loop_sim STATIC drive.cpp mission.cpp mission_file.cpp report.cpp vehicle.cpp window.cpp)
target_include_directories(bigha_closed_loop_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bigha_closed_loop_sim PUBLIC bigha_client bigha_core PRIVATE bigha_bench_support)
bigha_warnings(bigha_closed_loop_sim)

add_executable(bigha-closed-loop main.cpp)
target_link_libraries(bigha-closed-loop PRIVATE bigha_closed_loop_sim bigha_client bigha_idl bigha_core
                                                bigha_child_daemon bigha_bench_support bigha_cli_support Threads::Threads)
target_compile_definitions(bigha-closed-loop PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>"
                                                     BIGHA_DEFAULT_DATA_DIR="${BIGHA_DATA_DIR}"
                                                     BIGHA_MISSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/missions")
add_dependencies(bigha-closed-loop bighad)
bigha_warnings(bigha-closed-loop)

include(GoogleTest)
add_executable(bigha_test_closed_loop test_closed_loop.cpp)
target_link_libraries(bigha_test_closed_loop PRIVATE bigha_closed_loop_sim bigha_core GTest::gtest_main)
target_compile_definitions(bigha_test_closed_loop PRIVATE BIGHA_MISSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/missions"
                                                          BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
bigha_warnings(bigha_test_closed_loop)
gtest_discover_tests(bigha_test_closed_loop DISCOVERY_TIMEOUT 60 PROPERTIES LABELS closed_loop)

# The loop end to end: its own bighad on DDS domain 194, the real race-2 map; the missions must succeed
# and no plan may be refused for capacity. In scripts/test.sh again: the loaded-machine stall that kept it
# out was the daemon's per-client rate limit refusing the faster-than-real-time loop's plans (main.cpp,
# daemon_config), not the planner.
if(NOT EXISTS "${BIGHA_DATA_DIR}/maps/offroad/race-2.npy")
  message(STATUS "bigha: ${BIGHA_DATA_DIR}/maps/offroad/race-2.npy not found, no closed_loop.smoke test")
  return()
endif()
add_test(NAME closed_loop.smoke
         COMMAND bigha-closed-loop --smoke --domain-id 194 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(closed_loop.smoke PROPERTIES
  ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1"
  LABELS "closed_loop;closed_loop_mission"
  TIMEOUT 120
  RUN_SERIAL TRUE)
