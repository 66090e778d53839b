pkg_check_modules(CURL REQUIRED IMPORTED_TARGET libcurl)
file(GLOB SL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(steerlab_cli ${SL_CLI_SOURCES})
set_target_properties(steerlab_cli PROPERTIES OUTPUT_NAME steerlab)
# cJSON here only to read a daemon's error document in --server mode.
target_link_libraries(steerlab_cli PRIVATE steerlab PkgConfig::CURL PkgConfig::CJSON)
