/* fuzz_camfile.c - fuzz target of the camera file reader (src/host/camfile.c).
 *
 * libFuzzer target with -fsanitize=fuzzer, replay main() otherwise (see
 * fuzz_pts.c).  Invariants: no read outside text[len], every failure has a
 * message, a camera that parses passes vvs_camera_check and survives a
 * write + read round trip unchanged.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/camfile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size ? size : 1);
    vvs_camera cam, back;
    vvs_diag d;
    vvs_err rc;
    if (!text)
        return 0;
    if (size)
        memcpy(text, data, size);
    rc = vvs_camfile_parse(text, size, &cam, NULL, &d);
    free(text);
    if (rc != VVS_OK) {
        if (d.msg[0] == '\0')
            abort();
        return 0;
    }
    if (vvs_camera_check(&cam) != VVS_OK)
        abort();
    {
        char *out = NULL;
        size_t len = 0;
        FILE *f = tmpfile();
        long n;
        if (!f)
            return 0;
        if (vvs_camfile_write(f, &cam, -1.0) != VVS_OK)
            abort();
        n = ftell(f);
        rewind(f);
        out = malloc((size_t)n + 1);
        if (out && fread(out, 1, (size_t)n, f) == (size_t)n) {
            len = (size_t)n;
            if (vvs_camfile_parse(out, len, &back, NULL, &d) != VVS_OK ||
                back.model != cam.model || memcmp(back.p, cam.p, sizeof cam.p) != 0)
                abort();
        }
        free(out);
        fclose(f);
    }
    return 0;
}

#ifndef VVS_LIBFUZZER
#include "replay.h"
int main(int argc, char **argv)
{
    if (fuzz_replay_files(argc, argv) != 0)
        return 1;
    printf("fuzz_camfile: replayed %d input%s\n", argc - 1, argc == 2 ? "" : "s");
    return 0;
}
#endif
