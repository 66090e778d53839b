# libsteerlab: models, numerics, designs of experiments. Sources are picked up by folder, so a
# new model or part is one new file (plus its line in models/registry.c).
file(GLOB SL_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/parts/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/models/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/doe/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/run/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.c)
# The result store (store/): SQLite, Nettle's SHA-256 for cache keys, zlib for histories.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
add_library(steerlab STATIC ${SL_LIB_SOURCES})
target_include_directories(steerlab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(steerlab
  PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE lapack PkgConfig::FFTW PkgConfig::CMINPACK
          PkgConfig::DCONV PkgConfig::SQLITE3 PkgConfig::NETTLE PkgConfig::ZLIB
  PUBLIC ${SL_SUNDIALS_LIBS} Threads::Threads m)
