# bigha_cli_support: what every command line of the project shares (CLI11 parsing with the documented
# exit codes, --version with the git commit, validators whose messages name the unit).
find_package(CLI11 REQUIRED)  # CLI11::CLI11 (libcli11-dev, header-only)
set(BIGHA_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_version.cpp)
add_custom_target(bigha_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${BIGHA_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${BIGHA_VERSION_CPP}
  COMMENT "git commit for --version")
add_library(bigha_cli_support STATIC app.cpp ${BIGHA_VERSION_CPP})
add_dependencies(bigha_cli_support bigha_git_version)
target_include_directories(bigha_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(bigha_cli_support PRIVATE BIGHA_VERSION="${PROJECT_VERSION}")
target_link_libraries(bigha_cli_support PUBLIC CLI11::CLI11)
bigha_warnings(bigha_cli_support)
