/* file_list.c - the files a glob pattern matches (vvs/host/file_list.h). */
#define _POSIX_C_SOURCE 200809L /* glob, strdup */
#include "vvs/host/file_list.h"

#include <glob.h>
#include <stdlib.h>
#include <string.h>

static vvs_err reserve(vvs_file_list *l, size_t more)
{
    char **np;
    size_t want = (size_t)l->n + more;
    if (want <= (size_t)l->cap)
        return VVS_OK;
    if (want > (size_t)INT32_MAX / 2)
        return VVS_ERR_CAPACITY;
    np = realloc(l->paths, want * sizeof *np);
    if (!np)
        return VVS_ERR_CAPACITY;
    l->paths = np;
    l->cap = (int32_t)want;
    return VVS_OK;
}

vvs_err vvs_file_list_add(vvs_file_list *l, const char *path)
{
    char *copy;
    if (!l || !path)
        return VVS_ERR_INVALID;
    if (reserve(l, 1) != VVS_OK || !(copy = strdup(path)))
        return VVS_ERR_CAPACITY;
    l->paths[l->n++] = copy;
    return VVS_OK;
}

vvs_err vvs_file_list_glob(vvs_file_list *l, const char *pattern, vvs_diag *d)
{
    glob_t g;
    size_t k;
    int32_t n0;
    int r;
    vvs_diag_clear(d);
    if (!l || !pattern)
        return VVS_ERR_INVALID;
    r = glob(pattern, 0, NULL, &g);
    if (r == GLOB_NOMATCH) {
        vvs_diag_set(d, 0, "no file matches '%s'", pattern);
        return VVS_ERR_NOT_FOUND;
    }
    if (r != 0) {
        vvs_diag_set(d, 0, "cannot expand '%s'", pattern);
        return VVS_ERR_IO;
    }
    n0 = l->n;
    if (reserve(l, g.gl_pathc) != VVS_OK) {
        globfree(&g);
        vvs_diag_set(d, 0, "out of memory");
        return VVS_ERR_CAPACITY;
    }
    for (k = 0; k < g.gl_pathc; k++) {
        if (vvs_file_list_add(l, g.gl_pathv[k]) != VVS_OK) {
            while (l->n > n0)
                free(l->paths[--l->n]);
            globfree(&g);
            vvs_diag_set(d, 0, "out of memory");
            return VVS_ERR_CAPACITY;
        }
    }
    globfree(&g);
    return VVS_OK;
}

vvs_err vvs_file_list_free(vvs_file_list *l)
{
    int32_t i;
    if (!l)
        return VVS_ERR_INVALID;
    for (i = 0; i < l->n; i++)
        free(l->paths[i]);
    free(l->paths);
    memset(l, 0, sizeof *l);
    return VVS_OK;
}
