/* http_client.c — libcurl glue for `--server URL`. One easy handle per request: the CLI sends
 * one request per invocation, so connection reuse would buy nothing. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <curl/curl.h>

#include "http_client.h"

static size_t collect(char *data, size_t size, size_t n, void *user)
{
    sl_buf_append(user, data, size * n);
    return ((sl_buf *)user)->failed ? 0 : size * n;
}

int cli_http(const char *method, const char *base_url, const char *path, const char *body,
             sl_buf *response, long *status)
{
    char url[2048];
    size_t blen = strlen(base_url);
    while (blen > 0 && base_url[blen - 1] == '/')
        blen--;
    snprintf(url, sizeof url, "%.*s%s", (int)blen, base_url, path);
    CURL *curl = curl_easy_init();
    if (curl == NULL) {
        fprintf(stderr, "steerlab: cannot initialise libcurl\n");
        return 1;
    }
    struct curl_slist *headers = curl_slist_append(NULL, "Content-Type: application/json");
    headers = curl_slist_append(headers, "Accept: application/json");
    char errbuf[CURL_ERROR_SIZE] = "";
    curl_easy_setopt(curl, CURLOPT_URL, url);
    curl_easy_setopt(curl, CURLOPT_CUSTOMREQUEST, method);
    curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, collect);
    curl_easy_setopt(curl, CURLOPT_WRITEDATA, response);
    curl_easy_setopt(curl, CURLOPT_ERRORBUFFER, errbuf);
    curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT, 10L);
    /* HTTPS to a daemon with its own (e.g. self-signed) certificate: STEERLAB_CA_BUNDLE names
     * the PEM file to trust; verification stays on. */
    const char *ca = getenv("STEERLAB_CA_BUNDLE");
    if (ca && ca[0])
        curl_easy_setopt(curl, CURLOPT_CAINFO, ca);
    /* A run may take long, a stalled daemon must not hang the CLI forever: give up when less
     * than 1 byte/s arrives for 600 s (the daemon's default wall-time limit is lower). */
    curl_easy_setopt(curl, CURLOPT_LOW_SPEED_LIMIT, 1L);
    curl_easy_setopt(curl, CURLOPT_LOW_SPEED_TIME, 600L);
    if (body)
        curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body);
    CURLcode rc = curl_easy_perform(curl);
    if (rc == CURLE_OK)
        curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, status);
    curl_slist_free_all(headers);
    curl_easy_cleanup(curl);
    if (rc != CURLE_OK) {
        fprintf(stderr, "steerlab: %s %s: %s\n", method, url,
                errbuf[0] ? errbuf : curl_easy_strerror(rc));
        return 1;
    }
    return 0;
}

int cli_http_finish(const sl_buf *response, long status)
{
    const char *data = response->data ? response->data : "";
    if (status >= 200 && status < 300) {
        fputs(data, stdout);
        if (response->len == 0 || data[response->len - 1] != '\n')
            fputs("\n", stdout);
        return fflush(stdout) == 0 ? 0 : 1;
    }
    cJSON *doc = cJSON_ParseWithLength(data, response->len);
    const cJSON *error = cJSON_GetObjectItemCaseSensitive(doc, "error");
    const cJSON *msg = cJSON_GetObjectItemCaseSensitive(error, "message");
    if (cJSON_IsString(msg))
        fprintf(stderr, "steerlab: %s\n", msg->valuestring);
    else
        fprintf(stderr, "steerlab: server answered HTTP %ld: %.200s\n", status, data);
    cJSON_Delete(doc);
    return status >= 400 && status < 500 && status != 429 ? 2 : 1;
}
