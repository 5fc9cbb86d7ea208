/* collect.h - views of a target collected from a live source (collect.c). */
#ifndef VVS_CLI_COLLECT_H
#define VVS_CLI_COLLECT_H

#include "cli.h"
#include "source.h"

typedef struct collect_opts {
    int32_t nviews;     /* views wanted */
    long max_frames;    /* frames to look at, at most */
    double min_move_px; /* a view whose corners moved less than this, on average,
                           from some view already kept is a near duplicate */
    int32_t timeout_ms; /* wait for a frame */
    int progress;       /* nonzero: a line on stderr per view kept */
} collect_opts;

typedef struct collect_stats {
    long frames, found, not_found, duplicates, timeouts;
} collect_stats;

/* From the open source (src_open), detect t in every frame (the whole
 * frame) and keep up to o->nviews views, rejecting near duplicates, into
 * the tool's point set *out (views "frameNNNNNN" by sequence).  truth
 * (may be NULL; o->nviews entries) receives the synthetic true pose of each
 * view kept.  0 (however many views were kept) or -1 (message printed). */
int cli_collect_views(const char *cmd, const vvs_target *t, const collect_opts *o,
                      vvs_pts_set **out, collect_stats *st, vvs_pose *truth);

#endif /* VVS_CLI_COLLECT_H */
