/* Any bytes as a message on the skeleton or the marker channel, through
 * the daemon's whole handling (decode, angles, segmentation, engine,
 * publishing on memq:// with nobody listening). First byte: which channel
 * and, for valid-looking frames, how to mutate a real skeleton. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/lcm/node.h"
#include "sodnf/lcm/msg.h"

static sodnf_node_t *d;
static lcm_t *lcm;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!d) {
        lcm = lcm_create("memq://");
        sodnf_node_opts_t o;
        sodnf_pipeline_params_t p;
        sodnf_node_opts_default(&o);
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 64;
        p.eng.c_T = 5;
        o.field_every = 2;
        char err[256];
        d = sodnf_node_create(&o, &p, lcm, NULL, 1, err, sizeof err);
        if (!d)
            abort();
    }
    if (size < 1)
        return 0;
    const char *ch = (data[0] & 1) ? SODNF_MSG_CH_MARKER : SODNF_MSG_CH_SKELETON;
    if ((data[0] & 2) && size >= 1 + sizeof(sodnf_joints_frame_t)) {
        /* a structurally valid frame built from the bytes: all the angle
         * code's paths, not just the decoder's refusals */
        sodnf_joints_frame_t f;
        memcpy(&f, data + 1, sizeof f);
        f.num_joints = (int)((unsigned)f.num_joints % 26);
        f.joint_set = 1 + (int)((unsigned)f.joint_set % 3);
        unsigned char buf[1024];
        int n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
        if (n > 0)
            sodnf_node_handle(d, SODNF_MSG_CH_SKELETON, buf, n);
        return 0;
    }
    sodnf_node_handle(d, ch, data + 1, (int)(size - 1));
    return 0;
}
