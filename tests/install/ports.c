/* ports.c - an integrator's program on the installed capture ports: one
 * frame from the fake port, its pixels checked against vvs_fake_pattern.
 * Public API only; exit status 0 when all is well. */
#include <stdio.h>
#include "vvs/capture_fake.h"

static uint8_t mem[VVS_FAKE_MEM_LEN(64, 48, 1, 0, 2)];
static vvs_fake fake;

int main(void)
{
    vvs_capture_format want = {VVS_PIXFMT_GREY, 64, 48, 0, 0, 2, 0, 0, 0};
    vvs_capture cap;
    vvs_frame frame;
    int32_t x, bad = 0;
    fake.config.mem = mem;
    fake.config.mem_len = sizeof mem;
    cap = vvs_fake_capture(&fake);
    if (vvs_capture_open(&cap, NULL, &want, NULL) != VVS_OK || vvs_capture_start(&cap) != VVS_OK ||
        vvs_capture_acquire(&cap, 100, &frame) != VVS_OK) {
        printf("fake port: open/start/acquire FAILED\n");
        return 1;
    }
    for (x = 0; x < frame.image.width; x++)
        bad |= frame.image.data[x] != vvs_fake_pattern((uint32_t)x, 0, frame.sequence);
    if (vvs_capture_release(&cap, &frame) != VVS_OK || vvs_capture_stop(&cap) != VVS_OK ||
        vvs_capture_close(&cap) != VVS_OK || bad) {
        printf("fake port: frame or release/stop/close FAILED\n");
        return 1;
    }
    printf("ports: a %dx%d frame from the %s port\n", (int)frame.image.width, (int)frame.image.height,
           cap.ops->name);
    return 0;
}
