# The DDS types: idlc (Cyclone DDS 0.10, Debian cyclonedds-tools) turns steerlab.idl into
# steerlab.c / steerlab.h in this build directory. idlc_generate gives an INTERFACE library
# of those sources; `steerlab_idl` compiles them once (they build clean under -Wpedantic
# -Werror) and carries CycloneDDS::ddsc, so a user writes
# target_link_libraries(x PRIVATE steerlab_idl) and includes "steerlab.h".
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET steerlab_idl_sources FILES ${CMAKE_CURRENT_SOURCE_DIR}/steerlab.idl)
add_library(steerlab_idl STATIC ${CMAKE_CURRENT_BINARY_DIR}/steerlab.c)
add_dependencies(steerlab_idl steerlab_idl_sources)
target_include_directories(steerlab_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(steerlab_idl PUBLIC CycloneDDS::ddsc)
