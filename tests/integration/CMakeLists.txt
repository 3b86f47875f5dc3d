# Integration tests: a real bighad and the client library over loopback DDS. Each binary is one CTest
# test with its own DDS domain id (BIGHA_DOMAIN_ID, 100-180), so tests never see each other even when
# CTest runs them in parallel.
# fault_support: helpers without GoogleTest (the walled map and its unreachable, i.e. slow, request),
# also linked by the fault tests' client helper process.
add_library(bigha_fault_support STATIC fault_support.cpp)
target_link_libraries(bigha_fault_support PUBLIC bigha_client bigha_core)
bigha_warnings(bigha_fault_support)
add_library(bigha_itest_support STATIC daemon_process.cpp itest_main.cpp)
target_link_libraries(bigha_itest_support PUBLIC bigha_client bigha_core bigha_fault_support bigha_child_daemon GTest::gtest)
target_compile_definitions(bigha_itest_support PRIVATE BIGHA_BIGHAD_PATH="$<TARGET_FILE:bighad>"
                                                       BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
add_dependencies(bigha_itest_support bighad)
bigha_warnings(bigha_itest_support)

set(BIGHA_ITEST_NEXT_DOMAIN 101)
function(bigha_integration_test name)
  add_executable(bigha_itest_${name} test_${name}.cpp)
  target_link_libraries(bigha_itest_${name} PRIVATE bigha_itest_support bigha_client bigha_core GTest::gtest)
  target_compile_definitions(bigha_itest_${name} PRIVATE BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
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
