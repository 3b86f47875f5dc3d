# bigha_core: maps, collision, models and search. No DDS, protobuf or logging sinks here.
file(GLOB BIGHA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(bigha_core STATIC ${BIGHA_CORE_SOURCES})
target_include_directories(bigha_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(bigha_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fcl PNG::PNG yaml-cpp PkgConfig::CAIRO)
bigha_warnings(bigha_core)
