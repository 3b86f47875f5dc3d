# Hostile peers (issue 12): one test per attack class, each a real bighad against raw DDS
# participants that write whatever bytes they like, each on a DDS domain of its own (120-131; the
# integration tests use 101-110 and 181-185, the soak 190-192). Each asserts that the daemon keeps
# serving, that the victim's request ends exactly once with its own outcome, and that the attacker
# gets a refusal it can see. A few seconds each.
add_library(bigha_hostile_peer STATIC hostile_peer.cpp security_support.cpp)
target_include_directories(bigha_hostile_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bigha_hostile_peer PUBLIC bigha_itest_support bigha_idl bigha_client GTest::gtest)
bigha_warnings(bigha_hostile_peer)
target_compile_options(bigha_hostile_peer PRIVATE -Wno-restrict)  # GCC bug 105329, as below
# Not merged in unity builds: its listeners live in an anonymous namespace and HostilePeer::Impl holds
# them, which GCC refuses (-Wsubobject-linkage) once the file is included into a unity source.
set_target_properties(bigha_hostile_peer PROPERTIES UNITY_BUILD OFF)

# The test PKI that tests/integration's fixture bigha_security_ca makes.
set(BIGHA_SECURITY_TEST_DIR ${PROJECT_BINARY_DIR}/tests/integration/security)

# The hostile-peer tests' precompiled headers (tests/pch.cmake): Fast DDS's entities and the wire types.
bigha_test_pch_donor(bigha_test_pch_security [["hostile_peer.hpp"]] [["security_support.hpp"]]
  [["bigha/wire/topics.hpp"]] [["bigha/wire/bigha.h"]] [["bigha/core/map_generator.hpp"]]
  <fastdds/dds/domain/DomainParticipant.hpp> <fastdds/dds/publisher/Publisher.hpp>
  <fastdds/dds/publisher/DataWriter.hpp> <fastdds/dds/topic/Topic.hpp> <fastdds/dds/topic/TypeSupport.hpp>)
target_link_libraries(bigha_test_pch_security PRIVATE bigha_hostile_peer bigha_fault_support)
target_compile_options(bigha_test_pch_security PRIVATE -Wno-restrict)

# A flood from a process of its own (limits count processes: wire::process_account).
add_executable(bigha_flood_process flood_process.cpp)
target_link_libraries(bigha_flood_process PRIVATE bigha_hostile_peer)
bigha_test_pch_reuse(bigha_flood_process bigha_test_pch_security)
bigha_warnings(bigha_flood_process)
target_compile_options(bigha_flood_process PRIVATE -Wno-restrict)

function(bigha_security_test name domain)
  add_executable(bigha_security_${name} test_${name}.cpp)
  target_link_libraries(bigha_security_${name} PRIVATE bigha_hostile_peer bigha_fault_support)
  add_dependencies(bigha_security_${name} bigha_flood_process)
  bigha_test_pch_reuse(bigha_security_${name} bigha_test_pch_security)
  bigha_warnings(bigha_security_${name})
  # GCC 12 at -O3 reports -Wrestrict on short std::string assignments that cannot overlap (GCC bug 105329).
  target_compile_options(bigha_security_${name} PRIVATE -Wno-restrict)
  add_test(NAME security.${name} COMMAND bigha_security_${name})
  set_tests_properties(security.${name} PROPERTIES
    ENVIRONMENT "BIGHA_DOMAIN_ID=${domain};SKIP_DEFAULT_XML_FILE=1;BIGHA_TEST_SECURITY_DIR=${BIGHA_SECURITY_TEST_DIR}"
    LABELS "security;hostile"
    TIMEOUT 90
    ${ARGN})
endfunction()

bigha_security_test(long_keys 120)
bigha_security_test(spoofed_cancel 121)
bigha_security_test(squatted_ids 122)
bigha_security_test(forged_answers 123)
bigha_security_test(fake_daemon 124)
bigha_security_test(map_takeover 125)
bigha_security_test(stalled_reader 126 RUN_SERIAL TRUE)  # a latency comparison: alone on the machine
# The floods time the victim's answer (10 s): next to another DDS test on two cores the 6000-request
# flood took 40 s and the victim timed out (measured under ctest -j2), so they run alone too.
bigha_security_test(id_flood 127 RUN_SERIAL TRUE)
bigha_security_test(large_maps 128 RUN_SERIAL TRUE)
bigha_security_test(many_participants 130)
bigha_security_test(burst_answers 131)
# Secure mode: the test PKI of tests/integration (scripts/make_security_ca.sh, in the build tree).
bigha_security_test(secure_isolation 129 FIXTURES_REQUIRED bigha_security_ca)
