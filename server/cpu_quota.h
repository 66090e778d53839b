/* cpu_quota.h — private: how many CPUs this process may really use, for steerlabd's default
 * worker and HTTP thread counts. A container limited to one CPU on a 64-core node sees 64
 * online CPUs; the limit lives in its cgroup's CPU quota (and in its affinity mask). */
#ifndef SRV_CPU_QUOTA_H
#define SRV_CPU_QUOTA_H

#include <stddef.h>

/* The CPU quota of the cgroup named in SELF (a file in /proc/self/cgroup format) under the
 * cgroup mount ROOT, as a whole number of CPUs rounded up; 0 when no level has a quota.
 * Reads cgroup v2 `cpu.max` ("QUOTA PERIOD" or "max PERIOD") under ROOT and ROOT/unified,
 * and cgroup v1 `cpu.cfs_quota_us`/`cpu.cfs_period_us` under ROOT/<controllers> and
 * ROOT/cpu. Every level from the process's cgroup up to the mount's top is read and the
 * smallest quota wins (a parent's limit bounds its children); levels whose directory does
 * not exist are skipped (inside a container the mount's top is the container's cgroup).
 * Files that cannot be read or parsed count as "no quota". */
size_t srv_cpu_quota_limit(const char *root, const char *self);

/* The effective CPU count: the CPUs in this thread's affinity mask (sched_getaffinity; the
 * online count when that fails), lowered to the cgroup quota of /sys/fs/cgroup for
 * /proc/self/cgroup when one is set. At least 1. */
size_t srv_cpu_count(void);

#endif
