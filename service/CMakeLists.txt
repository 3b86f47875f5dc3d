# The bighad daemon: configuration, map store, request validation, session pool and the DDS side.
protobuf_generate(
  LANGUAGE cpp
  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/config.proto
  OUT_VAR BIGHA_CONFIG_PROTO_SOURCES
  APPEND_PATH
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
add_library(bigha_config_proto STATIC ${BIGHA_CONFIG_PROTO_SOURCES})
target_include_directories(bigha_config_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(bigha_config_proto PUBLIC protobuf::libprotobuf)

# The default configuration, embedded at build time from configs/bighad.pbtxt (generated, not committed).
set(BIGHA_DEFAULT_CONFIG_FILE ${PROJECT_SOURCE_DIR}/configs/bighad.pbtxt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BIGHA_DEFAULT_CONFIG_FILE})
file(READ ${BIGHA_DEFAULT_CONFIG_FILE} BIGHA_DEFAULT_CONFIG_TEXT)
configure_file(default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp @ONLY)

# The shipped vehicle profiles (configs/vehicles/*.yaml), embedded the same way: `vehicles { builtin: NAME }`.
file(GLOB BIGHA_BUILTIN_VEHICLE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/vehicles/*.yaml)
list(SORT BIGHA_BUILTIN_VEHICLE_FILES)
set(BIGHA_BUILTIN_VEHICLE_ENTRIES "")
foreach(vehicle_file ${BIGHA_BUILTIN_VEHICLE_FILES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${vehicle_file})
  get_filename_component(vehicle_name ${vehicle_file} NAME_WE)
  file(READ ${vehicle_file} vehicle_text)
  string(APPEND BIGHA_BUILTIN_VEHICLE_ENTRIES "      {\"${vehicle_name}\", R\"bigha_yaml(${vehicle_text})bigha_yaml\"},\n")
endforeach()
configure_file(builtin_vehicles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_vehicles.cpp @ONLY)

add_library(bigha_service STATIC
  builtin_maps.cpp
  client_rate_limiter.cpp
  config_loader.cpp
  daemon.cpp
  daemon_endpoints.cpp
  error_codes.cpp
  map_store.cpp
  memory_budget.cpp
  peer_registry.cpp
  pool_membership.cpp
  path_watches.cpp
  recent_paths.cpp
  reply_outbox.cpp
  request_validation.cpp
  session_pool.cpp
  signals.cpp
  vehicle_profiles.cpp
  watch_checker.cpp
  wire_convert.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_vehicles.cpp)
target_include_directories(bigha_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bigha_service PUBLIC bigha_core bigha_idl bigha_config_proto spdlog::spdlog Threads::Threads)
bigha_warnings(bigha_service)

add_executable(bighad bighad_main.cpp)
target_link_libraries(bighad PRIVATE bigha_service bigha_cli_support)
bigha_warnings(bighad)

# The service benchmark (bench/service_bench.cpp): not a test; run it by hand.
if(BIGHA_BUILD_BENCH AND BUILD_TESTING)
  add_executable(bigha_service_bench ${PROJECT_SOURCE_DIR}/bench/service_bench.cpp)
  target_link_libraries(bigha_service_bench PRIVATE bigha_client bigha_core bigha_cli_support)
  target_compile_definitions(bigha_service_bench PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>")
  add_dependencies(bigha_service_bench bighad)
  bigha_warnings(bigha_service_bench)
endif()
