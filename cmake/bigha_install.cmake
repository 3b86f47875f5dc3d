# `cmake --install`: the headers of core and the client library, the bigha::core and bigha::client
# targets with bighaConfig.cmake, and the bigha and bighad programs. The wire layer's static libraries
# go along (as bigha::idl_internal*) only because the static client links them; their headers stay private.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(BIGHA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bigha)

set_target_properties(bigha_core PROPERTIES EXPORT_NAME core)
set(bigha_install_targets bigha_core)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET bigha_client)
  set_target_properties(bigha_client PROPERTIES EXPORT_NAME client)
  set_target_properties(bigha_idl PROPERTIES EXPORT_NAME idl_internal)
  set_target_properties(bigha_idl_types PROPERTIES EXPORT_NAME idl_types_internal)
  list(APPEND bigha_install_targets bigha_client bigha_idl bigha_idl_types)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/client/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(BIGHA_HAS_CLIENT ON)
else()
  set(BIGHA_HAS_CLIENT OFF)
endif()
install(TARGETS ${bigha_install_targets} EXPORT bighaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(program bigha bighad)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(EXPORT bighaTargets NAMESPACE bigha:: DESTINATION ${BIGHA_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/bighaConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/bighaConfig.cmake INSTALL_DESTINATION ${BIGHA_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bighaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bighaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/bighaConfigVersion.cmake
        DESTINATION ${BIGHA_CMAKE_DIR})
