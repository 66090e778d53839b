pkg_check_modules(CURL REQUIRED IMPORTED_TARGET libcurl)
file(GLOB SL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# cmd_run_dds.c (`steerlab run --dds`) only with DDS: added below.
list(REMOVE_ITEM SL_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_run_dds.c)
add_executable(steerlab_cli ${SL_CLI_SOURCES})
set_target_properties(steerlab_cli PROPERTIES OUTPUT_NAME steerlab)
# cJSON here only to read a daemon's error document in --server mode; steerlab_mat for --mat.
# libzip for `steerlab fmu` (cmd_fmu.c), which packs the FMU binary of clients/fmu.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_link_libraries(steerlab_cli PRIVATE steerlab PkgConfig::CURL PkgConfig::CJSON
                                           steerlab_mat PkgConfig::LIBZIP)
add_dependencies(steerlab_cli steerlab_fmu)
target_compile_definitions(steerlab_cli PRIVATE
  SL_FMU_BINARY_BUILD="$<TARGET_FILE:steerlab_fmu>"
  SL_FMU_BINARY_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/steerlab/steerlab_fmu.so")

# sl_version.h (SL_VERSION, SL_GIT_REVISION) for --version, refreshed at every build.
add_custom_target(steerlab_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sl_version.h -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/sl_version.h VERBATIM)
add_dependencies(steerlab_cli steerlab_version)
target_include_directories(steerlab_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
if(SL_DDS)
  target_sources(steerlab_cli PRIVATE cmd_run_dds.c)
  target_link_libraries(steerlab_cli PRIVATE steerlab_ddsclient)
  target_compile_definitions(steerlab_cli PRIVATE SL_HAVE_DDS)
endif()
