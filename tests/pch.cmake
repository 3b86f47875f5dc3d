# Precompiled headers for the test executables. A test executable is one source file, so each of the
# ~60 would otherwise parse GoogleTest, the standard library and the bigha headers it tests on its own
# (1 to 3 s of the 3 to 13 s each takes). Each family (unit, service, integration, security) has a
# donor library that compiles the family's headers once; every executable of the family reuses its
# PCH (REUSE_FROM). A donor links what its family links and gets its definitions, because a PCH is
# only valid with the compile options it was built with. Every test still includes what it uses: the
# PCH only makes that cheap (a missing include in a test goes unnoticed while the PCH holds it).
set(BIGHA_TEST_PCH_STD
  <algorithm> <atomic> <chrono> <cmath> <condition_variable> <cstdint> <cstdio> <cstdlib> <cstring>
  <deque> <filesystem> <fstream> <functional> <limits> <map> <memory> <mutex> <queue> <random> <set>
  <sstream> <stdexcept> <string> <thread> <vector>)

# bigha_test_pch_donor(DONOR HEADERS...): the donor library DONOR with GoogleTest, the standard headers
# above and HEADERS; the caller links it and defines for it what the family's executables get.
function(bigha_test_pch_donor donor)
  add_library(${donor} OBJECT ${PROJECT_SOURCE_DIR}/tests/pch/donor.cpp)
  target_precompile_headers(${donor} PRIVATE <gtest/gtest.h> ${BIGHA_TEST_PCH_STD} ${ARGN})
  bigha_warnings(${donor})
endfunction()
function(bigha_test_pch_reuse target donor)
  target_precompile_headers(${target} REUSE_FROM ${donor})
endfunction()
