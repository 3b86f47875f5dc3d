# bigha_client: the C++ client library of bighad (included from the top-level CMakeLists.txt when
# BIGHA_BUILD_SERVICE is on). The CLI's daemon subcommands live in bigha_cli_daemon.
add_library(bigha_client STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/client.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/client_discovery.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/client_endpoints.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/client_maps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/client_requests.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/daemon_directory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/plan_handle.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/solution_event.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/status_names.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/wire_messages.cpp)
target_include_directories(bigha_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(bigha_client PUBLIC bigha_core PRIVATE bigha_idl Threads::Threads)
bigha_warnings(bigha_client)

# The daemon subcommands of the bigha CLI (plan --daemon, map publish, status). Needs
# bigha_cli_common (client/CMakeLists.txt) for parse_plan_args and the shared printing.
add_library(bigha_cli_daemon STATIC ${CMAKE_CURRENT_LIST_DIR}/cli_daemon.cpp)
target_include_directories(bigha_cli_daemon PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(bigha_cli_daemon PUBLIC bigha_client bigha_cli_common bigha_core)
target_compile_definitions(bigha_cli_daemon INTERFACE BIGHA_WITH_DAEMON_CLIENT)
bigha_warnings(bigha_cli_daemon)
