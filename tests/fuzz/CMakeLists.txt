# Fuzzing (issue 15): libFuzzer harnesses, built only in a clang build with -DSL_FUZZ=ON (the
# top-level CMakeLists.txt then builds lib and this folder only). tests/fuzz/run.sh builds and
# runs them for a bounded time; `deploy/local.sh fuzz HOURS` runs them for hours.
file(GLOB SL_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${SL_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE steerlab)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
