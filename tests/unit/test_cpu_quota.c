/* test_cpu_quota.c — server/cpu_quota.c against fake cgroup trees in a temporary directory:
 * cgroup v2 cpu.max, v1 CFS quota (joint and separate controller mounts), a parent's limit
 * bounding its child, the container case (own cgroup path absent, limit at the mount's top),
 * "no quota" and unreadable or malformed files.
 *
 * Unit tests link only libsteerlab; cpu_quota.c is steerlabd's, with no dependency beyond
 * libc, so it is compiled into this test directly. */
#define _GNU_SOURCE /* cpu_quota.c needs sched_getaffinity and CPU_ALLOC: before any header */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "../../server/cpu_quota.c"

typedef struct tree {
    char root[256]; /* the fake cgroup mount */
    char self[300]; /* the fake /proc/self/cgroup */
} tree;

/* Writes TEXT to ROOT/REL, creating the directories on the way. */
static void put(const tree *t, const char *rel, const char *text)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", t->root, rel);
    for (char *p = path + strlen(t->root) + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            mkdir(path, 0755);
            *p = '/';
        }
    }
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void set_self(const tree *t, const char *text)
{
    FILE *f = fopen(t->self, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int setup(void **state)
{
    tree *t = calloc(1, sizeof *t);
    snprintf(t->root, sizeof t->root, "/tmp/test_cpu_quota.XXXXXX");
    if (!t || !mkdtemp(t->root))
        return -1;
    snprintf(t->self, sizeof t->self, "%s/self", t->root);
    *state = t;
    return 0;
}

static int teardown(void **state)
{
    tree *t = *state;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", t->root);
    int rc = system(cmd);
    free(t);
    return rc == 0 ? 0 : -1;
}

/* 1.5 CPUs rounds up to 2; "max" is no quota. */
static void v2_root(void **state)
{
    tree *t = *state;
    set_self(t, "0::/\n");
    put(t, "cpu.max", "150000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 2);
    put(t, "cpu.max", "max 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);
    put(t, "cpu.max", "50000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 1);
}

/* The parent's 1 CPU bounds the child's 3; the child's 1 beats a parent's 4. */
static void v2_nested(void **state)
{
    tree *t = *state;
    set_self(t, "0::/a/b\n");
    put(t, "a/cpu.max", "100000 100000\n");
    put(t, "a/b/cpu.max", "300000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 1);
    put(t, "a/cpu.max", "400000 100000\n");
    put(t, "a/b/cpu.max", "100000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 1);
    put(t, "a/b/cpu.max", "max 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 4);
}

/* Inside a container without a cgroup namespace the path names the host's cgroup, absent
 * from the container's mount, whose top is the container's own cgroup. */
static void v2_container(void **state)
{
    tree *t = *state;
    set_self(t, "0::/kubepods.slice/pod1/cri-abc.scope\n");
    put(t, "cpu.max", "200000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 2);
}

/* Hybrid hosts mount v2 at ROOT/unified. */
static void v2_hybrid(void **state)
{
    tree *t = *state;
    set_self(t, "0::/svc\n");
    put(t, "unified/svc/cpu.max", "300000 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 3);
}

/* v1 with cpu and cpuacct mounted together, then a separate "cpu" mount; -1 is no quota. */
static void v1(void **state)
{
    tree *t = *state;
    set_self(t, "12:pids:/docker/x\n4:cpu,cpuacct:/docker/x\n0::/\n");
    put(t, "cpu,cpuacct/docker/x/cpu.cfs_quota_us", "50000\n");
    put(t, "cpu,cpuacct/docker/x/cpu.cfs_period_us", "100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 1);
    put(t, "cpu,cpuacct/docker/x/cpu.cfs_quota_us", "-1\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);

    set_self(t, "2:cpuacct:/\n1:cpu:/\n");
    put(t, "cpu/cpu.cfs_quota_us", "400000\n");
    put(t, "cpu/cpu.cfs_period_us", "100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 4);
    /* "cpuacct" alone is not the cpu controller: its quota files are never read */
    set_self(t, "2:cpuacct:/\n");
    put(t, "cpuacct/cpu.cfs_quota_us", "100000\n");
    put(t, "cpuacct/cpu.cfs_period_us", "100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);
}

/* Missing, empty and malformed files mean "no quota", never a crash or a zero count. */
static void malformed(void **state)
{
    tree *t = *state;
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0); /* no self file */
    set_self(t, "garbage without colons\n0::/\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0); /* no cpu.max */
    put(t, "cpu.max", "lots 100000\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);
    put(t, "cpu.max", "100000 0\n");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);
    put(t, "cpu.max", "");
    assert_int_equal(srv_cpu_quota_limit(t->root, t->self), 0);
    assert_int_equal(srv_cpu_quota_limit("/nonexistent-cgroup-root", t->self), 0);
}

/* On the real machine: at least one CPU and never more than the configured ones. */
static void real_count(void **state)
{
    (void)state;
    size_t n = srv_cpu_count();
    long conf = sysconf(_SC_NPROCESSORS_CONF);
    assert_true(n >= 1);
    if (conf > 0)
        assert_true(n <= (size_t)conf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(v2_root, setup, teardown),
        cmocka_unit_test_setup_teardown(v2_nested, setup, teardown),
        cmocka_unit_test_setup_teardown(v2_container, setup, teardown),
        cmocka_unit_test_setup_teardown(v2_hybrid, setup, teardown),
        cmocka_unit_test_setup_teardown(v1, setup, teardown),
        cmocka_unit_test_setup_teardown(malformed, setup, teardown),
        cmocka_unit_test(real_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
