# The DDS test bench: `steerlab-bench` (bench.c) on the client library `steerlab_ddsclient`
# (clients/ddsclient). Included from the top level only when SL_DDS is on.
# The input files are read by the CLI's CSV reader (one format and one set of messages).
add_executable(steerlab_bench bench.c bench_sweep.c bench_lockstep.c bench_csv.c
                              ${PROJECT_SOURCE_DIR}/clients/cli/input_csv.c)
set_target_properties(steerlab_bench PROPERTIES OUTPUT_NAME steerlab-bench)
target_include_directories(steerlab_bench PRIVATE ${PROJECT_SOURCE_DIR}/clients/cli)
target_link_libraries(steerlab_bench PRIVATE steerlab_ddsclient steerlab)

# `cmake --build … --target bench_dds` (and the top-level `bench`): DDS throughput and latency
# beside ddsperf in the same run (bench_dds.sh prints the figures).
if(TARGET steerlabd)
  add_custom_target(bench_dds
    COMMAND env STEERLABD=$<TARGET_FILE:steerlabd> BENCH=$<TARGET_FILE:steerlab_bench>
            SOURCE_DIR=${PROJECT_SOURCE_DIR} bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_dds.sh
    DEPENDS steerlabd steerlab_bench USES_TERMINAL VERBATIM)
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL add_dependencies bench bench_dds)
endif()
