# The DDS test bench: `steerlab-bench` (bench.c) on the client library `steerlab_ddsclient`
# (ddsclient.c), which `steerlab run --dds` and the DDS tests share. Included from the top
# level only when SL_DDS is on.
add_library(steerlab_ddsclient STATIC ddsclient.c)
target_include_directories(steerlab_ddsclient PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${PROJECT_SOURCE_DIR}/idl)
target_compile_definitions(steerlab_ddsclient PRIVATE SL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(steerlab_ddsclient PUBLIC steerlab_idl m)

add_executable(steerlab_bench bench.c)
set_target_properties(steerlab_bench PROPERTIES OUTPUT_NAME steerlab-bench)
target_link_libraries(steerlab_bench PRIVATE steerlab_ddsclient)
