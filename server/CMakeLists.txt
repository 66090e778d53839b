# steerlabd — the daemon: HTTP/JSON on libmicrohttpd and, with SL_DDS, DDS on Cyclone DDS,
# both on one job and one sweep registry.
add_executable(steerlabd main.c config.c auth.c http.c routes.c jobs.c sweeps.c reply.c stream.c
                         stream_output.c metrics.c store_glue.c store_routes.c)
if(SL_DDS)
  target_sources(steerlabd PRIVATE dds.c)
  target_include_directories(steerlabd PRIVATE ${PROJECT_SOURCE_DIR}/idl)
  target_link_libraries(steerlabd PRIVATE steerlab_idl)
  target_compile_definitions(steerlabd PRIVATE SL_HAVE_DDS SL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
target_link_libraries(steerlabd PRIVATE steerlab PkgConfig::MHD PkgConfig::CJSON Threads::Threads)

# The dashboard (clients/dashboard/index.html), served at GET /: embedded as a byte array in a
# C source generated in the build directory, regenerated whenever the page changes.
set(SL_DASHBOARD ${PROJECT_SOURCE_DIR}/clients/dashboard)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_html.c
  COMMAND ${CMAKE_COMMAND} -DIN=${SL_DASHBOARD}/index.html
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_html.c -P ${SL_DASHBOARD}/embed.cmake
  DEPENDS ${SL_DASHBOARD}/index.html ${SL_DASHBOARD}/embed.cmake
  COMMENT "Embedding clients/dashboard/index.html"
  VERBATIM)
target_sources(steerlabd PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/dashboard_html.c)
target_include_directories(steerlabd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# tests/api/client.c: a small streaming client for the black-box tests (many concurrent
# streams, frame order checks, disconnects, slow readers).
add_executable(steerlab_api_client ${PROJECT_SOURCE_DIR}/tests/api/client.c)
target_link_libraries(steerlab_api_client PRIVATE PkgConfig::CJSON Threads::Threads)
add_dependencies(steerlabd steerlab_api_client)

# HTTP bench: steerlabd against a minimal fixed-JSON libmicrohttpd server, measured with wrk.
add_executable(mhd_fixed ${PROJECT_SOURCE_DIR}/tests/bench/mhd_fixed.c)
target_link_libraries(mhd_fixed PRIVATE PkgConfig::MHD)
add_custom_target(bench_http
  COMMAND env STEERLABD=$<TARGET_FILE:steerlabd> MHD_FIXED=$<TARGET_FILE:mhd_fixed>
          CLIENT=$<TARGET_FILE:steerlab_api_client>
          bash ${PROJECT_SOURCE_DIR}/tests/bench/bench_http.sh
  DEPENDS steerlabd mhd_fixed steerlab_api_client
  USES_TERMINAL VERBATIM)
# The top-level `bench` target is created after this directory is read: attach to it at the
# end of the top-level directory.
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL add_dependencies bench bench_http)
