cmake_minimum_required(VERSION 3.25)
project(bigha VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BIGHA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BIGHA_TSAN "Build with ThreadSanitizer" OFF)
option(BIGHA_BUILD_SERVICE "Build the DDS wire layer, daemon and client" ON)
# Tests and benchmarks are optional, as CTest does it: -DBUILD_TESTING=OFF builds and installs the
# libraries and programs without GoogleTest, Google Benchmark or anything under tests/ and bench/.
include(CTest)
option(BIGHA_BUILD_BENCH "Build the benchmarks (with BUILD_TESTING)" ON)
option(BIGHA_BUILD_INTEGRATION_TESTS "Build the integration tests (real daemons over DDS)" ON)
# libFuzzer targets (fuzz/, scripts/fuzz.sh): needs clang and libclang-rt-14-dev. Instruments every
# target with ASan + UBSan + fuzzer coverage (without linking libFuzzer, which only the fuzz targets
# do), so one build tree serves both the sanitizer tests and the fuzzers (scripts/test.sh, stages 2
# and 4); `--target bigha_fuzz_all` builds only what the fuzzers need.
option(BIGHA_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
set(BIGHA_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the real maps (maps/street, maps/offroad, ...); never copied into the repository")

if(BIGHA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BIGHA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BIGHA_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BIGHA_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Link with lld where the toolchain has it (scripts/setup.sh installs it): about a quarter of the time
# GNU ld takes for a test executable (0.18 against 0.70 s; 0.37 against 1.09 s with ASan), and the
# suite links about 80 of them. -DBIGHA_LLD=OFF keeps the system linker.
option(BIGHA_LLD "Link with lld when the compiler accepts -fuse-ld=lld" ON)
if(BIGHA_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld BIGHA_HAVE_LLD)
  if(BIGHA_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# Warnings are errors in project code only (third-party headers come in as SYSTEM).
function(bigha_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)  # target yaml-cpp (0.7: not namespaced); map.yaml as map_server reads it
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # PkgConfig::CAIRO: PNG pictures and their text
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # every JSON the C++ reads or writes
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(cli_support)
if(BIGHA_BUILD_SERVICE)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_package(Protobuf 3.21 REQUIRED)
  find_package(spdlog REQUIRED)
  add_subdirectory(idl)
  add_subdirectory(service)
  include(client/lib.cmake)
endif()
if(BIGHA_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(client)
if(BUILD_TESTING)
  add_subdirectory(tests)
  if(BIGHA_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
  endif()
  include(tests/cli/help_version.cmake)
endif()
include(cmake/bigha_install.cmake)
