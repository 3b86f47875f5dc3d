# The wire layer: DDS types generated from bigha.idl at build time (nothing generated is committed),
# the one participant factory (loopback-only transports, optional DDS Security) and the topic names and QoS.
set(BIGHA_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/bigha/wire)
set(BIGHA_IDL_GENERATED
  ${BIGHA_IDL_GEN_DIR}/bigha.h
  ${BIGHA_IDL_GEN_DIR}/bigha.cxx
  ${BIGHA_IDL_GEN_DIR}/bighaPubSubTypes.h
  ${BIGHA_IDL_GEN_DIR}/bighaPubSubTypes.cxx)
find_program(FASTDDSGEN fastddsgen REQUIRED)
# -replace: without it fastddsgen silently keeps existing files and still exits 0.
add_custom_command(
  OUTPUT ${BIGHA_IDL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${BIGHA_IDL_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${BIGHA_IDL_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/bigha.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bigha.idl
  COMMENT "fastddsgen: generating the bigha wire types"
  VERBATIM)

# Generated code: no project warnings on it.
add_library(bigha_idl_types STATIC ${BIGHA_IDL_GEN_DIR}/bigha.cxx ${BIGHA_IDL_GEN_DIR}/bighaPubSubTypes.cxx)
target_include_directories(bigha_idl_types SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(bigha_idl_types PUBLIC fastrtps fastcdr)
set_target_properties(bigha_idl_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

# OpenSSL (which Fast DDS's security plugins use too) to check a secure-mode folder with clear messages.
find_package(OpenSSL REQUIRED)
add_library(bigha_idl STATIC client_filter.cpp endpoints.cpp footprint.cpp identity.cpp matched_peers.cpp participant.cpp security_files.cpp status_names.cpp topics.cpp
  wire_guard.cpp wire_schemas.cpp wire_topics.cpp)
target_include_directories(bigha_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bigha_idl PUBLIC bigha_idl_types bigha_core fastrtps fastcdr PRIVATE OpenSSL::Crypto)
bigha_warnings(bigha_idl)
