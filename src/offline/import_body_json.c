/*
 * Bodies as JSON: Azure Kinect / Orbbec body tracking and MediaPipe Pose
 * (parsed by azure.c and mediapipe.c into bodies), carried as Kinect v2
 * joints, one demonstration a body of a file; MediaPipe's CSV goes to the
 * skeleton CSV reader with MediaPipe's names.
 */
#include "import_internal.h"

/* kind 0 Azure Kinect / Orbbec, 1 MediaPipe */
static int body_json_file(const char *path, const opts_t *o, set_t *s, int kind)
{
    size_t len;
    char *text = read_whole(s, path, &len), err[1024];
    if (!text)
        return -1;
    const sodnf_remap_t *rm = sodnf_remap_get(kind ? SODNF_REMAP_MEDIAPIPE : SODNF_REMAP_AZURE);
    sodnf_bodies_t B;
    /* read in the file's unit; finish_file checks and applies it */
    int r = kind ? sodnf_mediapipe_read(text, len, 1.0, o->min_visibility, &B, err, sizeof err)
                 : sodnf_azure_read(text, len, 1.0, &B, err, sizeof err);
    free(text);
    if (r < 0) {
        REFUSE(s, "%s: %s", path, err);
        return -1;
    }
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int have_src[SODNF_REMAP_MAX];
    for (int j = 0; j < rm->num_joints; j++)
        have_src[j] = B.present[j] ? 7 : 0;
    char missing[512];
    list_missing(v2, rm, o->arm, have_src, 0, missing, sizeof missing);
    if (missing[0]) {
        REFUSE(s, "%s: no %s in joint_names: %s and the trunk need them", path,
                missing, arms_phrase(o->arm));
        sodnf_bodies_free(&B);
        return -1;
    }
    if (!B.n) {
        REFUSE(s, "%s: %d frames, nobody in any of them", path, B.frames);
        sodnf_bodies_free(&B);
        return -1;
    }
    int first = s->n;
    /* several people: the markers are for whichever body the daemon follows */
    if (add_file_demo(path, o, s, B.f, B.n, B.max_bodies > 1 ? 0 : B.f[0].body_id) < 0) {
        sodnf_bodies_free(&B);
        return -1;
    }
    int frames = B.frames, empty = B.empty_frames, maxb = B.max_bodies;
    B.f = NULL;
    /* MediaPipe names a person's own left and right seen from behind too:
     * facing away is a person walking away there, not a mirror */
    if (finish_file(path, o, s, first, v2, B.have, rm->name, rm->unit, 0) < 0 ||
        (!kind && check_facing(path, o, s, first, v2) < 0)) {
        free(s->d[--s->n].f);
        return -1;
    }
    NOTE(s, "  %d camera frames, %d with nobody, at most %d bod%s in one (each kept with its id)", frames,
            empty, maxb, maxb == 1 ? "y" : "ies");
    s->c.files++;
    return 0;
}

int sodnf_imp_read_azure(const char *path, set_t *s) { return body_json_file(path, &s->o, s, 0); }

int sodnf_imp_read_mediapipe(const char *path, set_t *s)
{
    size_t pl = strlen(path);
    if (pl > 4 && !strcasecmp(path + pl - 4, ".csv")) {
        /* MediaPipe as CSV: the skeleton CSV reader with its names */
        opts_t mo = s->o;
        snprintf(mo.joint_set, sizeof mo.joint_set, "mediapipe");
        return csv_file(path, &mo, s);
    }
    return body_json_file(path, &s->o, s, 1);
}
