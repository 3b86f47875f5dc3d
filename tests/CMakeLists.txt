include(GoogleTest)
include(pch.cmake)
# One test binary per file in unit/: tests/unit/test_<name>.cpp -> bigha_test_<name>.
file(GLOB BIGHA_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
function(bigha_unit_test_usage target)  # what a unit test and its PCH donor link and define
  target_link_libraries(${target} PRIVATE bigha_core bigha_cli_support GTest::gtest_main GTest::gmock fcl)
  target_compile_definitions(${target} PRIVATE BIGHA_DATA_DIR="${BIGHA_DATA_DIR}")
endfunction()
bigha_test_pch_donor(bigha_test_pch_unit <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>
  [["bigha/core/planner.hpp"]]
  [["bigha/core/map_io.hpp"]]
  [["bigha/core/map_snapshot.hpp"]]
  [["bigha/core/map_generator.hpp"]]
  [["bigha/core/collision.hpp"]]
  [["bigha/core/search/bi_igha.hpp"]]
  [["bigha/core/models/kinematic_car.hpp"]])
bigha_unit_test_usage(bigha_test_pch_unit)
foreach(src ${BIGHA_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "test_" "" short ${name})
  add_executable(bigha_test_${short} ${src})
  bigha_unit_test_usage(bigha_test_${short})
  bigha_test_pch_reuse(bigha_test_${short} bigha_test_pch_unit)
  bigha_warnings(bigha_test_${short})
  gtest_discover_tests(bigha_test_${short} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endforeach()
# The kinematic car's Reeds-Shepp lengths against OMPL's (tests/ompl/). OMPL 1.5's CMake config has no
# target, only OMPL_INCLUDE_DIRS and OMPL_LIBRARIES (the library and the boost libraries it links).
# scripts/setup.sh installs it; only a tree without OMPL goes without the test.
find_package(ompl 1.5 QUIET)
if(OMPL_FOUND)
  add_executable(bigha_test_ompl_reeds_shepp ompl/test_ompl_reeds_shepp.cpp)
  bigha_unit_test_usage(bigha_test_ompl_reeds_shepp)
  target_include_directories(bigha_test_ompl_reeds_shepp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_include_directories(bigha_test_ompl_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(bigha_test_ompl_reeds_shepp PRIVATE ${OMPL_LIBRARIES})
  bigha_warnings(bigha_test_ompl_reeds_shepp)
  gtest_discover_tests(bigha_test_ompl_reeds_shepp DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
else()
  message(STATUS "OMPL 1.5 not found: bigha_test_ompl_reeds_shepp is not built (scripts/setup.sh installs libompl-dev)")
endif()
if(BIGHA_BUILD_SERVICE)
  add_subdirectory(support)
  add_subdirectory(service)
  if(BIGHA_BUILD_INTEGRATION_TESTS)
    add_subdirectory(integration)
    add_subdirectory(security)
    add_subdirectory(interop)
  endif()
  add_subdirectory(soak)
endif()

# The command line, end to end (real maps, embedded default, bad input).
add_test(NAME cli.bigha COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:bigha> ${BIGHA_DATA_DIR}
                                 ${PROJECT_SOURCE_DIR}/docs/events.schema.json)
set_tests_properties(cli.bigha PROPERTIES LABELS "core;cli" TIMEOUT 120)
if(BIGHA_BUILD_SERVICE AND TARGET bighad)
  # The same event schema through a real daemon (DDS domain 197, loopback).
  add_test(NAME cli.bigha_daemon COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_daemon.sh $<TARGET_FILE:bigha>
                                         $<TARGET_FILE:bighad> ${PROJECT_SOURCE_DIR}/docs/events.schema.json)
  set_tests_properties(cli.bigha_daemon PROPERTIES LABELS "cli;integration" TIMEOUT 240
                       ENVIRONMENT "BIGHA_DOMAIN_ID=197;SKIP_DEFAULT_XML_FILE=1")
endif()
if(BIGHA_BUILD_SERVICE AND TARGET bighad)
  # bighad's command line and --check-config (no DDS: nothing joins a domain).
  add_test(NAME cli.bighad COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bighad.sh $<TARGET_FILE:bighad>)
  set_tests_properties(cli.bighad PROPERTIES LABELS "cli" TIMEOUT 60)
endif()

# The installed package and examples/ built against it from a separate CMake project (DDS domain 198).
add_test(NAME install.examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install_examples.sh ${CMAKE_COMMAND}
                                       ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.examples PROPERTIES LABELS "install" TIMEOUT 300
                     ENVIRONMENT "BIGHA_DOMAIN_ID=198;SKIP_DEFAULT_XML_FILE=1")

# The generated reference pages (docs/CLIENT_API.md, docs/CONFIG.md) match their sources.
add_test(NAME docs.current COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_docs.py --check)
set_tests_properties(docs.current PROPERTIES LABELS "docs" TIMEOUT 30)
