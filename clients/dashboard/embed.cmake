# embed.cmake — writes the dashboard page into a C source at build time (cmake -P, no xxd):
#   cmake -DIN=index.html -DOUT=dashboard_html.c -P embed.cmake
# The page becomes `const unsigned char srv_dashboard_html[]` (not NUL-terminated) and
# `const size_t srv_dashboard_html_len`, declared in server/dashboard.h.
file(READ "${IN}" hex HEX)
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
