/* cpu_quota.c — the effective CPU count from the affinity mask and the cgroup CPU quota
 * (cgroup v2 cpu.max, cgroup v1 CFS quota). The same rule the JVM and Go's runtime follow:
 * quota / period, rounded up, never above the CPUs the scheduler lets this thread use. */
#define _GNU_SOURCE
#include "cpu_quota.h"

#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { PATH_LEN = 4096 };

/* Reads the first line of PATH into BUF; 0 on success, -1 if it cannot be read. */
static int read_line(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    int rc = fgets(buf, (int)n, f) ? 0 : -1;
    fclose(f);
    return rc;
}

/* CPUs (rounded up) allowed by QUOTA microseconds per PERIOD; 0 for "no quota". */
static size_t cpus_of(long long quota, long long period)
{
    if (quota <= 0 || period <= 0)
        return 0;
    return (size_t)((quota + period - 1) / period);
}

/* cgroup v2: DIR/cpu.max holds "max 100000" or "150000 100000". */
static size_t v2_limit(const char *dir)
{
    char path[PATH_LEN], line[128], q[32];
    long long quota, period;
    if (snprintf(path, sizeof path, "%s/cpu.max", dir) >= (int)sizeof path ||
        read_line(path, line, sizeof line) != 0)
        return 0;
    if (sscanf(line, "%31s %lld", q, &period) != 2 || strcmp(q, "max") == 0)
        return 0;
    char *end;
    quota = strtoll(q, &end, 10);
    return *end == '\0' ? cpus_of(quota, period) : 0;
}

/* cgroup v1: DIR/cpu.cfs_quota_us ("-1" for none) over DIR/cpu.cfs_period_us. */
static size_t v1_limit(const char *dir)
{
    char path[PATH_LEN], line[64];
    long long quota, period;
    if (snprintf(path, sizeof path, "%s/cpu.cfs_quota_us", dir) >= (int)sizeof path ||
        read_line(path, line, sizeof line) != 0 || sscanf(line, "%lld", &quota) != 1)
        return 0;
    if (snprintf(path, sizeof path, "%s/cpu.cfs_period_us", dir) >= (int)sizeof path ||
        read_line(path, line, sizeof line) != 0 || sscanf(line, "%lld", &period) != 1)
        return 0;
    return cpus_of(quota, period);
}

/* The smallest quota over MOUNT/CG and each of its ancestors up to MOUNT itself; 0 if none.
 * CG is the cgroup path from /proc/self/cgroup ("/a/b"), modified in place. */
static size_t walk_up(const char *mount, char *cg, size_t (*limit)(const char *))
{
    size_t best = 0;
    char dir[PATH_LEN];
    struct stat st;
    if (stat(mount, &st) != 0 || !S_ISDIR(st.st_mode))
        return 0;
    for (;;) {
        size_t len = strlen(cg);
        while (len > 0 && cg[len - 1] == '/')
            cg[--len] = '\0';
        if (snprintf(dir, sizeof dir, "%s%s", mount, cg) < (int)sizeof dir) {
            size_t l = limit(dir);
            if (l > 0 && (best == 0 || l < best))
                best = l;
        }
        char *slash = strrchr(cg, '/');
        if (!slash)
            break;
        *slash = '\0';
    }
    return best;
}

/* True if the comma-separated controller list LIST names "cpu". */
static int names_cpu(const char *list)
{
    const char *p = list;
    while (*p) {
        size_t n = strcspn(p, ",");
        if (n == 3 && strncmp(p, "cpu", 3) == 0)
            return 1;
        p += n;
        if (*p == ',')
            p++;
    }
    return 0;
}

static size_t min_nonzero(size_t a, size_t b)
{
    if (a == 0)
        return b;
    if (b == 0)
        return a;
    return a < b ? a : b;
}

size_t srv_cpu_quota_limit(const char *root, const char *self)
{
    FILE *f = fopen(self, "r");
    if (!f)
        return 0;
    size_t best = 0;
    char line[PATH_LEN], mount[PATH_LEN], cg[PATH_LEN];
    while (fgets(line, sizeof line, f)) {
        /* "ID:CONTROLLERS:PATH"; v2 is "0::PATH" */
        line[strcspn(line, "\n")] = '\0';
        char *c1 = strchr(line, ':');
        char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        if (!c2)
            continue;
        *c1 = *c2 = '\0';
        const char *ctrl = c1 + 1, *path = c2 + 1;
        if (strlen(path) >= sizeof cg)
            continue;
        if (*ctrl == '\0') {
            const char *v2_mounts[] = {"", "/unified"};
            for (size_t i = 0; i < 2; i++) {
                snprintf(cg, sizeof cg, "%s", path);
                if (snprintf(mount, sizeof mount, "%s%s", root, v2_mounts[i]) < (int)sizeof mount)
                    best = min_nonzero(best, walk_up(mount, cg, v2_limit));
            }
        } else if (names_cpu(ctrl)) {
            const char *v1_mounts[] = {ctrl, "cpu"};
            for (size_t i = 0; i < 2; i++) {
                snprintf(cg, sizeof cg, "%s", path);
                if (snprintf(mount, sizeof mount, "%s/%s", root, v1_mounts[i]) < (int)sizeof mount)
                    best = min_nonzero(best, walk_up(mount, cg, v1_limit));
            }
        }
    }
    fclose(f);
    return best;
}

/* CPUs in this thread's affinity mask, sized for machines beyond CPU_SETSIZE; 0 on failure. */
static size_t affinity_count(void)
{
    long online = sysconf(_SC_NPROCESSORS_CONF);
    size_t ncpu = online > CPU_SETSIZE ? (size_t)online : CPU_SETSIZE;
    cpu_set_t *set = CPU_ALLOC(ncpu);
    if (!set)
        return 0;
    size_t size = CPU_ALLOC_SIZE(ncpu), n = 0;
    CPU_ZERO_S(size, set);
    if (sched_getaffinity(0, size, set) == 0)
        n = (size_t)CPU_COUNT_S(size, set);
    CPU_FREE(set);
    return n;
}

size_t srv_cpu_count(void)
{
    size_t n = affinity_count();
    if (n == 0) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        n = online > 0 ? (size_t)online : 1;
    }
    size_t quota = srv_cpu_quota_limit("/sys/fs/cgroup", "/proc/self/cgroup");
    if (quota > 0 && quota < n)
        n = quota;
    return n > 0 ? n : 1;
}
