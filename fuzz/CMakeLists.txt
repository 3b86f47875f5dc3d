# libFuzzer targets (top-level option BIGHA_FUZZ, clang only; scripts/fuzz.sh builds and runs them).
# The project libraries are instrumented by the top-level CMakeLists.txt (-fsanitize=fuzzer-no-link,
# address,undefined); the targets link libFuzzer's main. Seed corpora: fuzz/corpus/<target>/.
set(BIGHA_FUZZ_TARGETS)
function(bigha_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(BIGHA_FUZZ_TARGETS ${BIGHA_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

bigha_fuzz_target(fuzz_movingai bigha_core)
bigha_fuzz_target(fuzz_png bigha_core)
bigha_fuzz_target(fuzz_npy bigha_core)
bigha_fuzz_target(fuzz_ros_map bigha_core)
if(BIGHA_BUILD_SERVICE)
  bigha_fuzz_target(fuzz_config bigha_service)
  bigha_fuzz_target(fuzz_request bigha_service)
  bigha_fuzz_target(fuzz_map_update bigha_service)
  bigha_fuzz_target(fuzz_wire_guard bigha_idl bigha_core)
endif()
add_custom_target(bigha_fuzz_all DEPENDS ${BIGHA_FUZZ_TARGETS})
