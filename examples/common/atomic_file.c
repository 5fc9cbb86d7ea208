/* atomic_file.c - temporary file + fsync + rename (POSIX). */
#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

vvs_err atomic_open(atomic_file *af, const char *path, diag *d)
{
    size_t len;
    int fd = -1;
    unsigned attempt;
    af->f = NULL;
    af->path[0] = af->tmp[0] = '\0';
    len = strlen(path);
    if (len == 0 || len >= sizeof af->path) {
        diag_set(d, 0, "%s: output path empty or too long", len ? "(path)" : "(empty)");
        return VVS_ERR_INVALID;
    }
    memcpy(af->path, path, len + 1);
    /* O_EXCL with a pid-based name: no clash with a parallel run, and the
     * mode honours the umask like a plain fopen would (mkstemp forces 0600). */
    for (attempt = 0; attempt < 100 && fd < 0; attempt++) {
        snprintf(af->tmp, sizeof af->tmp, "%s.tmp%ld.%u", path, (long)getpid(), attempt);
        fd = open(af->tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        diag_set(d, 0, "%s: cannot create temporary file: %s", path, strerror(errno));
        af->tmp[0] = '\0';
        return VVS_ERR_IO;
    }
    af->f = fdopen(fd, "w");
    if (!af->f) {
        diag_set(d, 0, "%s: %s", path, strerror(errno));
        close(fd);
        remove(af->tmp);
        af->tmp[0] = '\0';
        return VVS_ERR_IO;
    }
    return VVS_OK;
}

vvs_err atomic_commit(atomic_file *af, diag *d)
{
    int bad;
    if (!af->f)
        return VVS_ERR_INVALID;
    bad = ferror(af->f) || fflush(af->f) != 0 || fsync(fileno(af->f)) != 0;
    if (bad) {
        diag_set(d, 0, "%s: write failed: %s", af->path, strerror(errno));
        atomic_abort(af);
        return VVS_ERR_IO;
    }
    if (fclose(af->f) != 0) {
        af->f = NULL;
        diag_set(d, 0, "%s: write failed: %s", af->path, strerror(errno));
        atomic_abort(af);
        return VVS_ERR_IO;
    }
    af->f = NULL;
    if (rename(af->tmp, af->path) != 0) {
        diag_set(d, 0, "%s: cannot replace: %s", af->path, strerror(errno));
        atomic_abort(af);
        return VVS_ERR_IO;
    }
    af->tmp[0] = '\0';
    return VVS_OK;
}

void atomic_abort(atomic_file *af)
{
    if (af->f) {
        fclose(af->f);
        af->f = NULL;
    }
    if (af->tmp[0]) {
        remove(af->tmp);
        af->tmp[0] = '\0';
    }
}
