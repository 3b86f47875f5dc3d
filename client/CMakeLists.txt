# The bigha command-line tool: offline planning always; the daemon subcommands when the DDS client
# library (client/lib.cmake, built with the service) is there.
add_library(bigha_cli_common STATIC plan_args.cpp plan_offline.cpp path_json.cpp events.cpp)
target_include_directories(bigha_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bigha_cli_common PUBLIC bigha_core bigha_cli_support nlohmann_json::nlohmann_json)
bigha_warnings(bigha_cli_common)

add_executable(bigha bigha_main.cpp)
target_link_libraries(bigha PRIVATE bigha_cli_common)
bigha_warnings(bigha)

# The daemon subcommands (plan --daemon, map publish, status) when the DDS client is built.
if(TARGET bigha_cli_daemon)
  target_link_libraries(bigha PRIVATE bigha_cli_daemon)
endif()
