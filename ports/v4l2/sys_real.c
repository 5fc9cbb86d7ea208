/* sys_real.c - the real system calls behind the V4L2 port (vvs_v4l2_sys).
 * Each wrapper turns -1/errno into a negative errno and retries nothing:
 * retrying EINTR is the port's job, so tests see it. */
#define _POSIX_C_SOURCE 200809L
#include "vvs/capture_v4l2.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

static int real_open(void *user, const char *path, int flags)
{
    int fd;
    (void)user;
    fd = open(path, flags);
    return fd < 0 ? -errno : fd;
}

static int real_close(void *user, int fd)
{
    (void)user;
    return close(fd) < 0 ? -errno : 0;
}

static int real_ioctl(void *user, int fd, unsigned long request, void *arg)
{
    int r;
    (void)user;
    r = ioctl(fd, request, arg);
    return r < 0 ? -errno : r;
}

static int real_mmap(void *user, size_t length, int prot, int flags, int fd, int64_t offset,
                     void **addr)
{
    void *p;
    (void)user;
    p = mmap(NULL, length, prot, flags, fd, (off_t)offset);
    if (p == MAP_FAILED)
        return -errno;
    *addr = p;
    return 0;
}

static int real_munmap(void *user, void *addr, size_t length)
{
    (void)user;
    return munmap(addr, length) < 0 ? -errno : 0;
}

static int real_poll(void *user, int fd, short events, short *revents, int timeout_ms)
{
    struct pollfd p;
    int r;
    (void)user;
    p.fd = fd;
    p.events = events;
    p.revents = 0;
    r = poll(&p, 1, timeout_ms);
    if (r < 0)
        return -errno;
    *revents = p.revents;
    return r;
}

static uint64_t real_now_ns(void *user)
{
    struct timespec ts;
    (void)user;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0;
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

const vvs_v4l2_sys vvs_v4l2_sys_real = {
    real_open, real_close, real_ioctl, real_mmap, real_munmap, real_poll, real_now_ns,
};
