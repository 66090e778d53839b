/* dashboard.h — private: the dashboard page (clients/dashboard/index.html), embedded into
 * steerlabd at build time by clients/dashboard/embed.cmake and served at GET /. */
#ifndef SRV_DASHBOARD_H
#define SRV_DASHBOARD_H

#include <stddef.h>

extern const unsigned char srv_dashboard_html[]; /* constant; not NUL-terminated */
extern const size_t srv_dashboard_html_len;      /* constant */

#endif
