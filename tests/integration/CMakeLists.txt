# Integration tests: a real bighad and the client library over loopback DDS. Each binary is one CTest
# test with its own DDS domain id (BIGHA_DOMAIN_ID, 100-180), so tests never see each other even when
# CTest runs them in parallel.
# fault_support: helpers without GoogleTest (the walled map and its unreachable, i.e. slow, request),
# also linked by the fault tests' client helper process.
add_library(bigha_fault_support STATIC fault_support.cpp)
target_include_directories(bigha_fault_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # also for tests/security
target_link_libraries(bigha_fault_support PUBLIC bigha_client bigha_core)
bigha_warnings(bigha_fault_support)
add_library(bigha_itest_support STATIC daemon_process.cpp itest_main.cpp)
# main() in an object of its own: a program with its own main (bigha_flood_process) links the rest.
set_source_files_properties(itest_main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(bigha_itest_support PUBLIC bigha_client bigha_core bigha_fault_support bigha_child_daemon GTest::gtest)
# bigha_flood_process (tests/security) links this library: tests that start it depend on it themselves.
target_compile_definitions(bigha_itest_support PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>"
                                                       BIGHA_FLOOD_PROCESS_PATH="$<TARGET_FILE:bigha_flood_process>"
                                                       BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
add_dependencies(bigha_itest_support bighad)
bigha_warnings(bigha_itest_support)

# The integration and fault tests' precompiled headers (tests/pch.cmake); the tests' own definitions
# (BIGHA_DATA_DIR, BIGHA_FAULT_CLIENT_HELPER) appear in none of these headers, so one PCH serves both.
bigha_test_pch_donor(bigha_test_pch_integration [["daemon_process.hpp"]] [["fault_support.hpp"]]
  [["bigha/client/client.hpp"]] [["bigha/core/map_generator.hpp"]])
target_link_libraries(bigha_test_pch_integration PRIVATE bigha_itest_support bigha_fault_support bigha_client
                      bigha_core bigha_cli_support GTest::gtest)

set(BIGHA_ITEST_NEXT_DOMAIN 101)
function(bigha_integration_test name)
  if(BIGHA_ITEST_NEXT_DOMAIN GREATER 106 AND BIGHA_ITEST_NEXT_DOMAIN LESS 110)
    message(FATAL_ERROR "DDS domains 107-109 belong to integration.security: give test_${name} another domain id")
  endif()
  add_executable(bigha_itest_${name} test_${name}.cpp)
  target_link_libraries(bigha_itest_${name} PRIVATE bigha_itest_support bigha_client bigha_core bigha_cli_support GTest::gtest)
  target_compile_definitions(bigha_itest_${name} PRIVATE BIGHA_DATA_DIR="${BIGHA_DATA_DIR}" BIGHA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  bigha_test_pch_reuse(bigha_itest_${name} bigha_test_pch_integration)
  bigha_warnings(bigha_itest_${name})
  add_test(NAME integration.${name} COMMAND bigha_itest_${name})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "BIGHA_DOMAIN_ID=${BIGHA_ITEST_NEXT_DOMAIN};SKIP_DEFAULT_XML_FILE=1"
    LABELS integration
    TIMEOUT 90)
  math(EXPR next "${BIGHA_ITEST_NEXT_DOMAIN} + 1")
  set(BIGHA_ITEST_NEXT_DOMAIN ${next} PARENT_SCOPE)
endfunction()

bigha_integration_test(plan_lifecycle)   # domain 101
bigha_integration_test(rejections)       # domain 102
bigha_integration_test(cancel_replace)   # domain 103
bigha_integration_test(map_stream)       # domain 104
bigha_integration_test(late_join)        # domain 105
bigha_integration_test(pool)             # domain 106
# 107-109: test_security; fairness (issue 7) gets 110.
set(BIGHA_ITEST_NEXT_DOMAIN 110)
bigha_integration_test(fairness)         # domain 110
add_dependencies(bigha_itest_fairness bigha_flood_process)
bigha_integration_test(immediate_replies)  # domain 111
bigha_integration_test(parity)           # domain 112: offline/daemon parity (issue 14)
bigha_integration_test(debug_trees)      # domain 113: search trees in daemon mode (issue 14)
bigha_integration_test(watch)            # domain 114: path-validity events (issue 24)

# Secure mode (DDS Security, issue 7): domains 107-109. A fixture makes the test PKI in the build tree
# (scripts/make_security_ca.sh; keys never leave the build folder).
set(BIGHA_SECURITY_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/security)
add_test(NAME integration.security_ca
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/make_security_ca.sh ${BIGHA_SECURITY_TEST_DIR})
set_tests_properties(integration.security_ca PROPERTIES
  FIXTURES_SETUP bigha_security_ca LABELS "integration;security" TIMEOUT 60)
add_executable(bigha_itest_security test_security.cpp)
target_link_libraries(bigha_itest_security PRIVATE bigha_itest_support bigha_client bigha_idl bigha_core GTest::gtest)
bigha_test_pch_reuse(bigha_itest_security bigha_test_pch_integration)
bigha_warnings(bigha_itest_security)
add_test(NAME integration.security COMMAND bigha_itest_security)
set_tests_properties(integration.security PROPERTIES
  ENVIRONMENT "BIGHA_DOMAIN_ID=107;SKIP_DEFAULT_XML_FILE=1;BIGHA_TEST_SECURITY_DIR=${BIGHA_SECURITY_TEST_DIR}"
  FIXTURES_REQUIRED bigha_security_ca
  LABELS "integration;security"
  TIMEOUT 90)

# Fault tests (issue 6): each its own DDS domain (181-185), each under 60 s.
add_executable(bigha_fault_client_helper fault_client_helper.cpp)
target_link_libraries(bigha_fault_client_helper PRIVATE bigha_fault_support)
bigha_warnings(bigha_fault_client_helper)

function(bigha_fault_test name domain)
  add_executable(bigha_itest_${name} test_${name}.cpp)
  target_link_libraries(bigha_itest_${name} PRIVATE bigha_itest_support bigha_fault_support GTest::gtest)
  target_compile_definitions(bigha_itest_${name} PRIVATE
    BIGHA_FAULT_CLIENT_HELPER="$<TARGET_FILE:bigha_fault_client_helper>")
  add_dependencies(bigha_itest_${name} bigha_fault_client_helper)
  bigha_test_pch_reuse(bigha_itest_${name} bigha_test_pch_integration)
  bigha_warnings(bigha_itest_${name})
  add_test(NAME integration.${name} COMMAND bigha_itest_${name})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "BIGHA_DOMAIN_ID=${domain};SKIP_DEFAULT_XML_FILE=1"
    LABELS "integration;fault"
    TIMEOUT 90)
endfunction()

bigha_fault_test(fault_client_kill 181)
bigha_fault_test(fault_daemon_restart 182)
bigha_fault_test(fault_map_under_plan 183)
bigha_fault_test(fault_burst 184)
bigha_fault_test(fault_sigterm 185)
