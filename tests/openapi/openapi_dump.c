/* openapi_dump.c — prints srv_openapi()'s document on stdout, so tests/openapi/openapi.sh can
 * validate it without a daemon route (and compare it with GET /v1/openapi.json when served). */
#include <stdio.h>

#include "openapi.h"

int main(void)
{
    sl_buf b = {0};
    srv_openapi(&b);
    int rc = b.failed || b.data == NULL || fwrite(b.data, 1, b.len, stdout) != b.len;
    sl_buf_free(&b);
    return rc;
}
