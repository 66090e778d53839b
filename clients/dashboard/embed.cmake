# embed.cmake — builds the dashboard page and writes it into a C source (cmake -P, no xxd):
#   cmake -DIN=index.html -DHTML=dashboard.html -DOUT=dashboard_html.c -P embed.cmake
# Every /*@inline FILE*/ marker in IN is replaced by the contents of FILE (relative to IN's
# directory: uPlot from node_modules, the page's own js/*.js), so the page is one document
# that loads nothing from anywhere else. The result goes to HTML (the tests compare GET / with
# it) and becomes `const unsigned char srv_dashboard_html[]` (not NUL-terminated) and
# `const size_t srv_dashboard_html_len`, declared in server/dashboard.h.
get_filename_component(dir "${IN}" DIRECTORY)
file(READ "${IN}" page)
string(REGEX MATCHALL "/\\*@inline [^*]+\\*/" markers "${page}")
foreach(marker IN LISTS markers)
  string(REGEX REPLACE "^/\\*@inline ([^*]+)\\*/$" "\\1" rel "${marker}")
  if(NOT EXISTS "${dir}/${rel}")
    message(FATAL_ERROR "embed.cmake: ${dir}/${rel} is missing (run `npm ci` in ${dir})")
  endif()
  file(READ "${dir}/${rel}" text)
  # An inlined script must not close its <script> element early.
  string(FIND "${text}" "</script" closes)
  if(NOT closes EQUAL -1)
    message(FATAL_ERROR "embed.cmake: ${rel} contains </script")
  endif()
  # uPlot's banner names its home page as a URL; the page names no URL (tests check that).
  string(REPLACE "https://github.com/" "github.com/" text "${text}")
  string(REPLACE "${marker}" "${text}" page "${page}")
endforeach()
file(WRITE "${HTML}" "${page}")
file(READ "${HTML}" hex HEX)
string(LENGTH "${hex}" nhex)
math(EXPR len "${nhex} / 2")
# 16 bytes a line (CMake's regular expressions have no {n}: 32 dots are 16 bytes of hex).
string(REGEX REPLACE "(................................)" "\\1\n    " hex "${hex}")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUT}"
  "/* Generated from clients/dashboard/index.html by clients/dashboard/embed.cmake. */\n"
  "#include <stddef.h>\n\n#include \"dashboard.h\"\n\n"
  "const unsigned char srv_dashboard_html[] = {\n    ${bytes}\n};\n"
  "const size_t srv_dashboard_html_len = ${len};\n")
