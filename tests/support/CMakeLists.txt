# Helpers shared by the tools that start a bighad of their own (tests/soak, bench/closed_loop).
add_library(bigha_child_daemon STATIC child_daemon.cpp)
target_include_directories(bigha_child_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bigha_child_daemon PUBLIC Threads::Threads)
bigha_warnings(bigha_child_daemon)
