# steerlab_ddsclient: the client side of steerlabd's DDS interface (ddsclient.c), shared by
# the test bench (clients/bench), `steerlab run --dds` (clients/cli) and the DDS tests.
# Included from the top level only when SL_DDS is on, after idl/ (steerlab_idl).
add_library(steerlab_ddsclient STATIC ddsclient.c)
target_include_directories(steerlab_ddsclient PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${PROJECT_SOURCE_DIR}/idl)
target_compile_definitions(steerlab_ddsclient PRIVATE SL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(steerlab_ddsclient PUBLIC steerlab_idl m)
