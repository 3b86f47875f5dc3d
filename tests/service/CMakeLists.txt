# Service units without DDS traffic: one test binary per file, tests/service/test_<name>.cpp ->
# bigha_service_test_<name>, linked against the daemon's library.
file(GLOB BIGHA_SERVICE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
bigha_test_pch_donor(bigha_test_pch_service <fastdds/dds/topic/TopicDataType.hpp>
  [["bigha/wire/bighaPubSubTypes.h"]] [["bigha/wire/wire_schemas.hpp"]] [["bigha/core/map_generator.hpp"]])
target_link_libraries(bigha_test_pch_service PRIVATE bigha_service GTest::gtest_main)
foreach(src ${BIGHA_SERVICE_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "test_" "" short ${name})
  add_executable(bigha_service_test_${short} ${src})
  target_link_libraries(bigha_service_test_${short} PRIVATE bigha_service GTest::gtest_main)
  bigha_test_pch_reuse(bigha_service_test_${short} bigha_test_pch_service)
  bigha_warnings(bigha_service_test_${short})
  gtest_discover_tests(bigha_service_test_${short} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS service)
endforeach()
# All of them, for builds that make only what they run (scripts/test.sh's ThreadSanitizer stage).
add_custom_target(bigha_service_tests)
foreach(src ${BIGHA_SERVICE_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "test_" "" short ${name})
  add_dependencies(bigha_service_tests bigha_service_test_${short})
endforeach()
# The fuzz seed corpus it checks lives in the source tree.
target_compile_definitions(bigha_service_test_fuzz_seeds PRIVATE BIGHA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
