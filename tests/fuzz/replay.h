/* replay.h - the part of every fuzz target's replay main() (built without
 * libFuzzer) that feeds the files named on the command line to
 * LLVMFuzzerTestOneInput, as libFuzzer would run a corpus. */
#ifndef VVS_FUZZ_REPLAY_H
#define VVS_FUZZ_REPLAY_H

#include <stdint.h>
#include <stdio.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Runs the target on each of argv[1..argc) (the first 2 MiB of each file);
 * returns 1 when a file cannot be opened. */
static int fuzz_replay_files(int argc, char **argv)
{
    static uint8_t buf[1 << 21];
    int i;
    for (i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        size_t n;
        if (!f) {
            perror(argv[i]);
            return 1;
        }
        n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, n);
    }
    return 0;
}

#endif /* VVS_FUZZ_REPLAY_H */
