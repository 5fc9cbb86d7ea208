/* fuzz_image.c - fuzz target of the image decoders (src/host/imgfile.c:
 * PGM/PPM, and JPEG / PNG through their libraries when built with them).
 *
 * Built with -fsanitize=fuzzer it is a libFuzzer target; without it, main()
 * replays the files named on the command line.  Invariants: a decoded image
 * has a size within the limits and every pixel written (MSan / valgrind see
 * the reads below); a failure leaves no image and says why.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* a private copy, so ASan sees any read past the end */
    uint8_t *bytes = malloc(size ? size : 1);
    vvs_grey_image g;
    vvs_diag d;
    vvs_err rc;
    if (!bytes)
        return 0;
    if (size)
        memcpy(bytes, data, size);
    rc = vvs_imgfile_decode(bytes, size, &g, &d);
    if (rc == VVS_OK) {
        size_t k, n;
        unsigned sum = 0;
        if (!g.data || g.width < 1 || g.height < 1 || g.width > VVS_IMGFILE_MAX_SIDE ||
            g.height > VVS_IMGFILE_MAX_SIDE)
            abort();
        n = (size_t)g.width * (size_t)g.height;
        for (k = 0; k < n; k++)
            sum += g.data[k];
        if (sum == 0xFFFFFFFFu) /* keeps the loop */
            abort();
        vvs_grey_image_free(&g);
    } else if (g.data || g.width || d.msg[0] == '\0') {
        abort();
    }
    free(bytes);
    return 0;
}

#ifndef VVS_LIBFUZZER
#include "replay.h"
int main(int argc, char **argv)
{
    if (fuzz_replay_files(argc, argv) != 0)
        return 1;
    printf("fuzz_image: replayed %d input%s\n", argc - 1, argc == 2 ? "" : "s");
    return 0;
}
#endif
