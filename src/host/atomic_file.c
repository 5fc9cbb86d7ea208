/* atomic_file.c - temporary file + fsync + rename (POSIX), or write-through
 * for what a rename would destroy (devices, FIFOs, standard output). */
#define _POSIX_C_SOURCE 200809L
#include "vvs/host/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* af->target := a link's contents, relative to the directory holding it. */
static int follow(vvs_atomic_file *af, const char *link, size_t n)
{
    const char *slash = strrchr(af->target, '/');
    size_t keep = link[0] == '/' || !slash ? 0 : (size_t)(slash - af->target) + 1;
    if (keep + n >= sizeof af->target)
        return -1;
    memcpy(af->target + keep, link, n);
    af->target[keep + n] = '\0';
    return 0;
}

static vvs_err lost(const vvs_atomic_file *af, vvs_diag *d)
{
    vvs_diag_set(d, 0, "%s: its symbolic links do not lead to a file that can be replaced",
                 af->path);
    return VVS_ERR_IO;
}

/* Follow af->target's symbolic links to the regular file stat(2) found
 * (want), or to where a dangling link leads (want NULL).  A link whose
 * contents are not a path (/proc/PID/fd/N to a pipe) or a chain that
 * changes meanwhile ends elsewhere: an error. */
static vvs_err resolve(vvs_atomic_file *af, const struct stat *want, vvs_diag *d)
{
    char link[VVS_ATOMIC_PATH_MAX];
    struct stat st;
    int hop;
    for (hop = 0; hop <= VVS_ATOMIC_MAX_LINKS; hop++) {
        ssize_t n;
        if (lstat(af->target, &st) != 0)
            return !want && errno == ENOENT ? VVS_OK : lost(af, d);
        if (!S_ISLNK(st.st_mode))
            return want && st.st_dev == want->st_dev && st.st_ino == want->st_ino ? VVS_OK
                                                                                  : lost(af, d);
        n = readlink(af->target, link, sizeof link);
        if (n < 0 || follow(af, link, (size_t)n) != 0)
            return lost(af, d);
    }
    return lost(af, d);
}

static vvs_err wrap(vvs_atomic_file *af, int fd, vvs_diag *d)
{
    af->f = fdopen(fd, "w");
    if (af->f)
        return VVS_OK;
    vvs_diag_set(d, 0, "%s: %s", af->path, strerror(errno));
    close(fd);
    vvs_atomic_abort(af);
    return VVS_ERR_IO;
}

/* A temporary file next to af->target, with old's permission bits if given. */
static vvs_err open_replace(vvs_atomic_file *af, const struct stat *old, vvs_diag *d)
{
    int fd = -1;
    unsigned attempt;
    /* O_EXCL with a pid-based name: no clash with a parallel run, and the
     * mode honours the umask like a plain fopen would (mkstemp forces 0600). */
    for (attempt = 0; attempt < 100 && fd < 0; attempt++) {
        snprintf(af->tmp, sizeof af->tmp, "%s.tmp%ld.%u", af->target, (long)getpid(), attempt);
        fd = open(af->tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        vvs_diag_set(d, 0, "%s: cannot create temporary file: %s", af->path, strerror(errno));
        af->tmp[0] = '\0';
        return VVS_ERR_IO;
    }
    af->kind = VVS_ATOMIC_REPLACE;
    if (old && fchmod(fd, old->st_mode & 0777) != 0) {
        vvs_diag_set(d, 0, "%s: cannot set the mode: %s", af->path, strerror(errno));
        close(fd);
        vvs_atomic_abort(af);
        return VVS_ERR_IO;
    }
    return wrap(af, fd, d);
}

static int is_through(mode_t m)
{
    return S_ISCHR(m) || S_ISBLK(m) || S_ISFIFO(m);
}

/* Open the device or FIFO that stat(2) found at af->path (a FIFO waits for
 * a reader); refuse what was swapped for a file in between.  Opened by the
 * path as given: /dev/tty and /dev/stdout open what they stand for. */
static vvs_err open_through(vvs_atomic_file *af, const struct stat *st, vvs_diag *d)
{
    struct stat now;
    int fd = open(af->path, O_WRONLY | O_NOCTTY);
    if (fd < 0) {
        vvs_diag_set(d, 0, "%s: %s", af->path, strerror(errno));
        return VVS_ERR_IO;
    }
    if (fstat(fd, &now) != 0 || (now.st_mode & S_IFMT) != (st->st_mode & S_IFMT)) {
        vvs_diag_set(d, 0, "%s: changed while being opened", af->path);
        close(fd);
        return VVS_ERR_IO;
    }
    af->kind = VVS_ATOMIC_THROUGH;
    return wrap(af, fd, d);
}

static vvs_err refuse(const vvs_atomic_file *af, mode_t m, vvs_diag *d)
{
    vvs_diag_set(d, 0, "%s: is a %s, not a file to write", af->path,
                 S_ISDIR(m) ? "directory" : S_ISSOCK(m) ? "socket" : "special file");
    return VVS_ERR_IO;
}

vvs_err vvs_atomic_open(vvs_atomic_file *af, const char *path, vvs_diag *d)
{
    struct stat st;
    int exists;
    vvs_err e;
    size_t len = strlen(path);
    af->f = NULL;
    af->kind = VVS_ATOMIC_REPLACE;
    af->path[0] = af->target[0] = af->tmp[0] = '\0';
    if (len == 0 || len >= sizeof af->path) {
        vvs_diag_set(d, 0, "%s: output path empty or too long", len ? "(path)" : "(empty)");
        return VVS_ERR_INVALID;
    }
    memcpy(af->path, path, len + 1);
    if (strcmp(path, "-") == 0) {
        af->kind = VVS_ATOMIC_STDOUT;
        af->f = stdout;
        return VVS_OK;
    }
    exists = stat(path, &st) == 0;
    if (!exists && errno != ENOENT) {
        vvs_diag_set(d, 0, "%s: %s", path, strerror(errno));
        return VVS_ERR_IO;
    }
    if (exists && is_through(st.st_mode))
        return open_through(af, &st, d);
    if (exists && !S_ISREG(st.st_mode))
        return refuse(af, st.st_mode, d);
    memcpy(af->target, path, len + 1);
    if ((e = resolve(af, exists ? &st : NULL, d)) != VVS_OK)
        return e;
    return open_replace(af, exists ? &st : NULL, d);
}

/* fsync, where the file has something to sync: a device or FIFO may say it
 * does not support it. */
static int synced(const vvs_atomic_file *af)
{
    if (fsync(fileno(af->f)) == 0)
        return 1;
    return af->kind == VVS_ATOMIC_THROUGH &&
           (errno == EINVAL || errno == EROFS || errno == ENOTSUP);
}

/* Flush, sync and close af->f (NULL afterwards); 0 when all went well, else
 * the errno of the first failure. */
static int finish(vvs_atomic_file *af)
{
    int err = 0;
    if (ferror(af->f) || fflush(af->f) != 0 || !synced(af))
        err = errno ? errno : EIO; /* ferror: the failed write's errno may be gone */
    if (fclose(af->f) != 0 && !err)
        err = errno;
    af->f = NULL;
    return err;
}

static vvs_err commit_stdout(vvs_atomic_file *af, vvs_diag *d)
{
    int bad = ferror(af->f) || fflush(af->f) != 0;
    af->f = NULL;
    if (!bad)
        return VVS_OK;
    vvs_diag_set(d, 0, "standard output: write failed: %s", strerror(errno));
    return VVS_ERR_IO;
}

vvs_err vvs_atomic_commit(vvs_atomic_file *af, vvs_diag *d)
{
    int err;
    if (!af->f)
        return VVS_ERR_INVALID;
    if (af->kind == VVS_ATOMIC_STDOUT)
        return commit_stdout(af, d);
    if ((err = finish(af)) != 0) {
        vvs_diag_set(d, 0, "%s: write failed: %s", af->path, strerror(err));
        vvs_atomic_abort(af);
        return VVS_ERR_IO;
    }
    if (af->kind == VVS_ATOMIC_THROUGH)
        return VVS_OK;
    if (rename(af->tmp, af->target) != 0) {
        vvs_diag_set(d, 0, "%s: cannot replace: %s", af->path, strerror(errno));
        vvs_atomic_abort(af);
        return VVS_ERR_IO;
    }
    af->tmp[0] = '\0';
    return VVS_OK;
}

void vvs_atomic_abort(vvs_atomic_file *af)
{
    if (af->f && af->kind != VVS_ATOMIC_STDOUT)
        fclose(af->f);
    af->f = NULL;
    if (af->tmp[0]) {
        remove(af->tmp);
        af->tmp[0] = '\0';
    }
}
