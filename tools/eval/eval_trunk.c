/* make eval-import: what a trunk frame made from the shoulders and hips
 * (the MediaPipe reader's, which has no spine joints) costs against the
 * tracker's own SpineMid and SpineShoulder. Every skeleton frame of a log
 * gets its angles twice, each way with its own angle module; prints the
 * RMS difference per angle (degrees) over the frames both accept, and the
 * angle between the two trunk axes.
 *   eval_trunk LOG NAME [right|left] */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sodnf/arm.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"

#define PI 3.14159265358979323846

static double wrap(double a) { return atan2(sin(a), cos(a)); }

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: eval_trunk LOG NAME [right|left]\n");
        return 2;
    }
    int side = argc > 3 && !strcmp(argv[3], "left") ? SODNF_ARM_LEFT : SODNF_ARM_RIGHT;
    char err[512];
    sodnf_arm_params_t ap;
    sodnf_arm_params_default(&ap);
    ap.side = side;
    sodnf_arm_t *A = sodnf_arm_create(&ap, err, sizeof err), *B = sodnf_arm_create(&ap, err, sizeof err);
    sodnf_log_reader_t *r = sodnf_log_open(argv[1], 0, err, sizeof err);
    if (!r || !A || !B) {
        fprintf(stderr, "eval_trunk: %s\n", err);
        return 1;
    }
    sodnf_log_event_t ev;
    double se[7] = {0}, axis = 0;
    long n = 0, frames = 0, nk[7] = {0};
    int got;
    while ((got = sodnf_log_next(r, &ev, err, sizeof err)) > 0) {
        if (strcmp(ev.channel, SODNF_MSG_CH_SKELETON))
            continue;
        sodnf_joints_frame_t f, g;
        if (sodnf_msg_decode_frame(ev.data, ev.datalen, &f) != SODNF_MSG_OK)
            continue;
        frames++;
        const sodnf_joint_set_t *set = sodnf_joints_get(f.joint_set);
        if (!set)
            continue;
        const sodnf_joints_arm_t *J = &set->arm[side], *K = &set->arm[1 - side];
        int hl = sodnf_joints_find(set, "HipLeft"), hr = sodnf_joints_find(set, "HipRight");
        g = f;
        int need[] = {J->shoulder, K->shoulder, hl, hr}, ok = 1;
        for (int i = 0; i < 4; i++)
            ok &= f.state[need[i]] == SODNF_JOINT_TRACKED;
        if (!ok)
            continue;
        double ss[3], sm[3], y0[3], y1[3], n0 = 0, n1 = 0, d = 0;
        for (int a = 0; a < 3; a++) {
            ss[a] = 0.5 * (f.position[J->shoulder][a] + f.position[K->shoulder][a]);
            sm[a] = 0.5 * ss[a] + 0.25 * (f.position[hl][a] + f.position[hr][a]);
            g.position[J->spine_shoulder][a] = (float)ss[a];
            g.position[J->spine_mid][a] = (float)sm[a];
            y0[a] = f.position[J->spine_shoulder][a] - f.position[J->spine_mid][a];
            y1[a] = ss[a] - sm[a];
            n0 += y0[a] * y0[a];
            n1 += y1[a] * y1[a];
            d += y0[a] * y1[a];
        }
        g.state[J->spine_shoulder] = g.state[J->spine_mid] = SODNF_JOINT_TRACKED;
        sodnf_arm_result_t ra, rb;
        int ea = sodnf_arm_compute(A, &f, &ra), eb = sodnf_arm_compute(B, &g, &rb);
        if (ea || eb)
            continue;
        n++;
        axis += acos(fmin(1, fmax(-1, d / sqrt(n0 * n1)))) * 180 / PI;
        for (int k = 0; k < 7; k++)
            if ((ra.valid & rb.valid) >> k & 1 && !((ra.held | rb.held) >> k & 1)) {
                double e = wrap(ra.theta[k] - rb.theta[k]) * 180 / PI;
                se[k] += e * e;
                nk[k]++;
            }
    }
    if (got < 0) {
        fprintf(stderr, "eval_trunk: %s\n", err);
        return 1;
    }
    printf("| %s | %ld of %ld | %.1f |", argv[2], n, frames, n ? axis / n : 0);
    for (int k = 0; k < 7; k++)
        if (nk[k])
            printf(" %.1f |", sqrt(se[k] / nk[k]));
        else
            printf(" - |");
    printf("\n");
    sodnf_log_close(r);
    sodnf_arm_destroy(A);
    sodnf_arm_destroy(B);
    return 0;
}
