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

# The sources compile once, position-independent, into an object library; the static library
# (what the programs and tests link) and the shared one (installed for users) are both made
# from those objects, so the shared variant costs one link, not a second compile.
add_library(steerlab_objects OBJECT ${SL_LIB_SOURCES})
set_target_properties(steerlab_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(steerlab_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(steerlab_objects
  PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::FFTW PkgConfig::CMINPACK PkgConfig::GSL
          PkgConfig::DCONV PkgConfig::SQLITE3 PkgConfig::NETTLE PkgConfig::ZLIB)

add_library(steerlab STATIC $<TARGET_OBJECTS:steerlab_objects>)
target_include_directories(steerlab PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(steerlab
  PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE lapack PkgConfig::FFTW PkgConfig::CMINPACK PkgConfig::GSL
          PkgConfig::DCONV PkgConfig::SQLITE3 PkgConfig::NETTLE PkgConfig::ZLIB
  PUBLIC ${SL_SUNDIALS_LIBS} Threads::Threads m)

# MAT files (mat/): libmatio, for the CLI's --mat and the daemon's ?format=mat. A library of
# its own above libsteerlab, so the installed libsteerlab does not pull in matio.
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
add_library(steerlab_mat STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mat/mat_file.c)
target_include_directories(steerlab_mat PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mat)
target_link_libraries(steerlab_mat PUBLIC steerlab PRIVATE PkgConfig::MATIO)

add_library(steerlab_shared SHARED $<TARGET_OBJECTS:steerlab_objects>)
set_target_properties(steerlab_shared PROPERTIES OUTPUT_NAME steerlab
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(steerlab_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(steerlab_shared
  PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE lapack PkgConfig::FFTW PkgConfig::CMINPACK PkgConfig::GSL
          PkgConfig::DCONV PkgConfig::SQLITE3 PkgConfig::NETTLE PkgConfig::ZLIB
          ${SL_SUNDIALS_LIBS} Threads::Threads m)

# Install: headers, both libraries and steerlab.pc (docs/install.md). The .pc file is written
# at install time so it names the prefix actually installed to (cmake --install --prefix P).
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/steerlab
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(TARGETS steerlab steerlab_shared
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(SL_PC_SUNDIALS "")
foreach(lib sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
  string(APPEND SL_PC_SUNDIALS " -l${lib}")
endforeach()
# The prefix stays a placeholder until install time.
set(SL_PC_PREFIX "@CMAKE_INSTALL_PREFIX@")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/steerlab.pc.in
               ${CMAKE_CURRENT_BINARY_DIR}/steerlab.pc.tmpl @ONLY)
install(CODE "configure_file(\"${CMAKE_CURRENT_BINARY_DIR}/steerlab.pc.tmpl\"
                             \"${CMAKE_CURRENT_BINARY_DIR}/steerlab.pc\" @ONLY)")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/steerlab.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
