/* fuzz_targetspec.c - fuzz target of the target specs on the command line
 * (src/host/targetspec.c).
 *
 * Built with -fsanitize=fuzzer it is a libFuzzer target; without it, main()
 * replays the files named on the command line.  Invariants: a failure says
 * why and leaves the target untouched; an accepted target passes
 * vvs_target_check, and its formatted spec parses back to the same target.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/targetspec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *spec = malloc(size + 1);
    vvs_target t, t2, sentinel;
    char buf[VVS_TARGETSPEC_MAX_LEN];
    vvs_diag d;
    if (!spec)
        return 0;
    if (size)
        memcpy(spec, data, size);
    spec[size] = '\0';
    memset(&sentinel, 0x5A, sizeof sentinel);
    t = sentinel;
    if (vvs_targetspec_parse(spec, &t, &d) != VVS_OK) {
        if (d.msg[0] == '\0' || memcmp(&t, &sentinel, sizeof t) != 0)
            abort();
    } else {
        if (vvs_target_check(&t) != VVS_OK)
            abort();
        if (vvs_targetspec_format(&t, buf, sizeof buf) != VVS_OK ||
            vvs_targetspec_parse(buf, &t2, &d) != VVS_OK || t2.type != t.type || t2.rows != t.rows ||
            t2.cols != t.cols || t2.spacing != t.spacing || t2.radius != t.radius)
            abort();
    }
    free(spec);
    return 0;
}

#ifndef VVS_LIBFUZZER
#include "replay.h"
int main(int argc, char **argv)
{
    if (fuzz_replay_files(argc, argv) != 0)
        return 1;
    printf("fuzz_targetspec: replayed %d input%s\n", argc - 1, argc == 2 ? "" : "s");
    return 0;
}
#endif
