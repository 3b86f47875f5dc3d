# cli.help_version: --help and --version of every program of the project (included from the top-level
# CMakeLists.txt after bench/, so that every target is known).
set(bigha_programs bigha)
foreach(program bighad bigha-bi-compare bigha-closed-loop bigha-experiments bigha_service_bench bigha-soak)
  if(TARGET ${program})
    list(APPEND bigha_programs $<TARGET_FILE:${program}>)
  endif()
endforeach()
list(TRANSFORM bigha_programs REPLACE "^bigha$" "$<TARGET_FILE:bigha>")
add_test(NAME cli.help_version COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_help_version.sh ${bigha_programs})
set_tests_properties(cli.help_version PROPERTIES LABELS "cli" TIMEOUT 60)
