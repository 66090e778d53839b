# DDS round-trip tests (tests/dds/*.sh): each drives the real steerlabd and steerlab-bench on
# its own DDS domain (10, 11, … in file order), so they may run in parallel without seeing
# each other. Every participant reads deploy/cyclonedds/loopback.xml through CYCLONEDDS_URI:
# interface lo, multicast off, unicast peer 127.0.0.1 — no DDS packet leaves the machine.
# Included from tests/CMakeLists.txt when SL_DDS is on.
if(NOT TARGET steerlabd)
  return()
endif()
file(GLOB SL_DDS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
list(SORT SL_DDS_TESTS)
set(domain 10)
foreach(script ${SL_DDS_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME dds.${name} COMMAND bash ${script})
  set_tests_properties(dds.${name} PROPERTIES TIMEOUT 180
    ENVIRONMENT "STEERLABD=$<TARGET_FILE:steerlabd>;BENCH=$<TARGET_FILE:steerlab_bench>;STEERLAB=$<TARGET_FILE:steerlab_cli>;SOURCE_DIR=${PROJECT_SOURCE_DIR};BUILD_DIR=${PROJECT_BINARY_DIR};DDS_DOMAIN=${domain};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  math(EXPR domain "${domain} + 1")
endforeach()
