# Two small programs built against an *installed* bigha (cmake --install), as another project would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
# plan_in_process uses bigha::core only; plan_through_daemon sends the same problem to a running bighad.
cmake_minimum_required(VERSION 3.25)
project(bigha_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(bigha 0.1 REQUIRED)

add_executable(plan_in_process plan_in_process.cpp)
target_link_libraries(plan_in_process PRIVATE bigha::core)

if(TARGET bigha::client)
  add_executable(plan_through_daemon plan_through_daemon.cpp)
  target_link_libraries(plan_through_daemon PRIVATE bigha::client)
endif()
