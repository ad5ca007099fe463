/*
 * BVH motion capture files: the hierarchy and motion parsed by bvh.c, its
 * joints named to the Kinect v2 set by a built-in naming or --map, one
 * demonstration a file.
 */
#include "import_internal.h"

static int bvh_file(const char *path, const opts_t *o, set_t *s)
{
    size_t len;
    char *text = read_whole(s, path, &len), err[1024];
    if (!text)
        return -1;
    sodnf_bvh_t *b = sodnf_bvh_parse(text, len, err, sizeof err);
    free(text);
    if (!b) {
        REFUSE(s, "%s: %s", path, err);
        return -1;
    }
    int rc = -1;
    sodnf_bvh_map_t m;
    double (*pos)[3] = NULL;
    sodnf_joints_frame_t *fr = NULL;
    if (o->map) {
        size_t ml;
        char *mt = read_whole(s, o->map, &ml);
        if (!mt)
            goto done;
        int r = sodnf_bvh_map_parse(b, mt, &m, err, sizeof err);
        free(mt);
        if (r < 0) {
            REFUSE(s, "--map %s: %s", o->map, err);
            goto done;
        }
        char miss[256];
        if (sodnf_bvh_map_missing(&m, o->arm, miss, sizeof miss)) {
            REFUSE(s, "--map %s: no BVH joint for %s (%s and the trunk need them)",
                    o->map, miss, arms_phrase(o->arm));
            goto done;
        }
    } else if (sodnf_bvh_map_builtin(b, o->arm, &m, err, sizeof err) < 0) {
        REFUSE(s, "%s: no built-in joint naming fits this skeleton for %s (%s); "
                        "give --map FILE",
                path, arms_phrase(o->arm), err);
        goto done;
    }
    int nf = sodnf_bvh_num_frames(b);
    if (nf != sodnf_bvh_declared_frames(b))
        NOTE(s, "%s: note: its header says %d frames, it holds %d whole frame lines: "
                        "all %d read", path, sodnf_bvh_declared_frames(b), nf, nf);
    pos = grow(s, NULL, (size_t)sodnf_bvh_num_joints(b), sizeof(double[3]));
    fr = pos ? grow(s, NULL, (size_t)(nf ? nf : 1), sizeof(sodnf_joints_frame_t)) : NULL;
    if (!fr)
        goto done;
    for (int i = 0; i < nf; i++)
        sodnf_bvh_frame(b, &m, i, 1.0, pos, &fr[i]);
    int first = s->n, have[SODNF_JOINTS_MAX];
    for (int k = 0; k < SODNF_JOINTS_MAX; k++)
        have[k] = m.joint[k] >= 0;
    if (add_file_demo(path, o, s, fr, nf, 1) < 0)
        goto done;
    fr = NULL;
    char src[64];
    snprintf(src, sizeof src, "BVH (%s naming)", m.name);
    if (finish_file(path, o, s, first, sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2), have, src, 0,
                    !strcmp(m.name, "cmu")) < 0) {
        free(s->d[--s->n].f);
        goto done;
    }
    s->c.files++;
    rc = 0;
done:
    free(pos);
    free(fr);
    sodnf_bvh_destroy(b);
    return rc;
}

int sodnf_imp_read_bvh(const char *path, set_t *s) { return bvh_file(path, &s->o, s); }
