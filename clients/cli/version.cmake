# version.cmake — writes OUT (a C header) with the project version and the git revision
# (`git describe --always --dirty`, "unknown" outside a checkout or without git). Run at every
# build by the steerlab_version target; the header is only rewritten when its text changes, so
# an unchanged revision recompiles nothing.
set(rev "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE out RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND out)
    set(rev ${out})
  endif()
endif()
set(text "#define SL_VERSION \"${VERSION}\"\n#define SL_GIT_REVISION \"${rev}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
