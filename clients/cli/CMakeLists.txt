pkg_check_modules(CURL REQUIRED IMPORTED_TARGET libcurl)
file(GLOB SL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# cmd_run_dds.c (`steerlab run --dds`) only with DDS: added below.
list(REMOVE_ITEM SL_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_run_dds.c)
add_executable(steerlab_cli ${SL_CLI_SOURCES})
set_target_properties(steerlab_cli PROPERTIES OUTPUT_NAME steerlab)
# cJSON here only to read a daemon's error document in --server mode.
target_link_libraries(steerlab_cli PRIVATE steerlab PkgConfig::CURL PkgConfig::CJSON)
if(SL_DDS)
  target_sources(steerlab_cli PRIVATE cmd_run_dds.c)
  target_link_libraries(steerlab_cli PRIVATE steerlab_ddsclient)
  target_compile_definitions(steerlab_cli PRIVATE SL_HAVE_DDS)
endif()
