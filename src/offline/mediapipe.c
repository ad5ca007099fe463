/* MediaPipe Pose world landmarks as JSON (sodnf/offline/bodyjson.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/json.h"


/* a landmark: {"x","y","z"[,"visibility"]} or [x, y, z[, visibility]] */
static int landmark(const sodnf_json_t *d, int lm, double p[3], double *vis)
{
    *vis = 1;
    if (sodnf_json_type(d, lm) == SODNF_JSON_OBJECT) {
        static const char *k[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; a++)
            if (sodnf_json_finite(d, sodnf_json_get(d, lm, k[a]), &p[a]) < 0)
                return -1;
        int v = sodnf_json_get(d, lm, "visibility");
        if (v >= 0 && sodnf_json_finite(d, v, vis) < 0)
            return -1;
        return 0;
    }
    if (sodnf_json_type(d, lm) != SODNF_JSON_ARRAY || sodnf_json_count(d, lm) < 3 || sodnf_json_count(d, lm) > 4)
        return -1;
    int a = 0;
    for (int v = sodnf_json_first(d, lm); v >= 0; v = sodnf_json_next(d, v), a++)
        if (sodnf_json_finite(d, v, a < 3 ? &p[a] : vis) < 0)
            return -1;
    return 0;
}

static int is_landmark_list(const sodnf_json_t *d, int node)
{
    int e = sodnf_json_first(d, node);
    int t = sodnf_json_type(d, e);
    if (t == SODNF_JSON_OBJECT)
        return 1;
    if (t == SODNF_JSON_ARRAY) /* [x, y, z] numbers: a landmark; else a person */
        return sodnf_json_type(d, sodnf_json_first(d, e)) == SODNF_JSON_NUMBER;
    return 0;
}

int sodnf_mediapipe_read(const char *text, size_t len, double scale, double min_visibility,
                         sodnf_bodies_t *out, char *err, size_t errlen)
{
    const sodnf_remap_t *set = sodnf_remap_get(SODNF_REMAP_MEDIAPIPE);
    memset(out, 0, sizeof *out);
    out->set = set;
    int present[SODNF_REMAP_MAX];
    for (int i = 0; i < SODNF_REMAP_MAX; i++)
        present[i] = 1;
    sodnf_bodies_set_have(out, present);
    char jerr[200];
    sodnf_json_t *d = sodnf_json_parse(text, len, jerr, sizeof jerr);
    if (!d) {
        snprintf(err, errlen, "not JSON: %s", jerr);
        return -1;
    }
    int frames = 0;
    if (sodnf_json_type(d, 0) == SODNF_JSON_OBJECT)
        frames = sodnf_json_get(d, 0, "frames");
    if (sodnf_json_type(d, frames) != SODNF_JSON_ARRAY) {
        snprintf(err, errlen, "neither an array of frames nor an object with \"frames\"");
        goto fail;
    }
    int fi = 0;
    int64_t last_t = INT64_MIN;
    for (int fr = sodnf_json_first(d, frames); fr >= 0; fr = sodnf_json_next(d, fr), fi++) {
        if (sodnf_json_type(d, fr) != SODNF_JSON_OBJECT) {
            snprintf(err, errlen, "frame %d is not an object", fi + 1);
            goto fail;
        }
        double t;
        int k;
        if ((k = sodnf_json_get(d, fr, "timestamp_usec")) >= 0 || (k = sodnf_json_get(d, fr, "timestamp_us")) >= 0)
            t = sodnf_json_finite(d, k, &t) < 0 ? NAN : t;
        else if ((k = sodnf_json_get(d, fr, "timestamp_ms")) >= 0)
            t = sodnf_json_finite(d, k, &t) < 0 ? NAN : t * 1e3;
        else if ((k = sodnf_json_get(d, fr, "time")) >= 0)
            t = sodnf_json_finite(d, k, &t) < 0 ? NAN : t * 1e6;
        else
            t = NAN;
        if (!isfinite(t) || fabs(t) > 9e15) {
            snprintf(err, errlen, "frame %d (line %d): no time (\"time\" in s, \"timestamp_ms\" or "
                                  "\"timestamp_usec\")",
                     fi + 1, sodnf_json_line(d, fr));
            goto fail;
        }
        int64_t ut = (int64_t)llround(t);
        if (ut < last_t) {
            snprintf(err, errlen, "frame %d (line %d): its time goes back", fi + 1, sodnf_json_line(d, fr));
            goto fail;
        }
        last_t = ut;
        int lms = sodnf_json_get(d, fr, "pose_world_landmarks");
        if (lms < 0)
            lms = sodnf_json_get(d, fr, "world_landmarks");
        if (lms < 0) {
            int img = sodnf_json_get(d, fr, "pose_landmarks");
            if (img < 0)
                img = sodnf_json_get(d, fr, "landmarks");
            snprintf(err, errlen,
                     img >= 0 ? "frame %d: image landmarks (normalised to the picture, not metres): dump "
                                "pose_world_landmarks instead"
                              : "frame %d: no \"pose_world_landmarks\" (or \"world_landmarks\")",
                     fi + 1);
            goto fail;
        }
        if (sodnf_json_type(d, lms) == SODNF_JSON_NULL) { /* nobody in the picture */
            out->frames++;
            out->empty_frames++;
            continue;
        }
        if (sodnf_json_type(d, lms) != SODNF_JSON_ARRAY) {
            snprintf(err, errlen, "frame %d: the landmarks are not an array", fi + 1);
            goto fail;
        }
        /* one person's landmarks, or a list of people */
        int people[64], np = 0;
        if (sodnf_json_count(d, lms) == 0)
            np = 0;
        else if (is_landmark_list(d, lms))
            people[np++] = lms;
        else if (sodnf_json_count(d, lms) > 64) {
            snprintf(err, errlen, "frame %d: %d people, more than 64", fi + 1, sodnf_json_count(d, lms));
            goto fail;
        } else
            for (int p = sodnf_json_first(d, lms); p >= 0; p = sodnf_json_next(d, p))
                people[np++] = p;
        out->frames++;
        if (!np)
            out->empty_frames++;
        if (np > out->max_bodies)
            out->max_bodies = np;
        for (int pi = 0; pi < np; pi++) {
            int n = sodnf_json_count(d, people[pi]);
            if (n != 33 || sodnf_json_type(d, people[pi]) != SODNF_JSON_ARRAY) {
                snprintf(err, errlen, "frame %d: %d landmarks, MediaPipe Pose has 33 (%s)", fi + 1, n,
                         n == 21 ? "21 is a hand" : n == 17 || n == 18 ? "17/18 is a COCO or OpenPose body"
                                                                        : "another joint set");
                goto fail;
            }
            double pos[SODNF_REMAP_MAX][3];
            int st[SODNF_REMAP_MAX], j = 0;
            for (int lm = sodnf_json_first(d, people[pi]); lm >= 0; lm = sodnf_json_next(d, lm), j++) {
                double vis;
                if (landmark(d, lm, pos[j], &vis) < 0 || fabs(pos[j][0]) > 1e9 || fabs(pos[j][1]) > 1e9 ||
                    fabs(pos[j][2]) > 1e9) {
                    snprintf(err, errlen, "frame %d: landmark %d (%s) is not {x, y, z, visibility} in numbers",
                             fi + 1, j, set->names[j]);
                    goto fail;
                }
                if (!(vis >= 0 && vis <= 1)) { /* a probability: anything else is not MediaPipe's */
                    snprintf(err, errlen, "frame %d: landmark %d (%s): visibility %g is not in [0, 1]", fi + 1, j,
                             set->names[j], vis);
                    goto fail;
                }
                for (int a = 0; a < 3; a++)
                    pos[j][a] *= scale;
                st[j] = vis >= min_visibility ? SODNF_JOINT_TRACKED : SODNF_JOINT_NOT_TRACKED;
            }
            if (sodnf_bodies_put(out, (const double(*)[3])pos, st, ut, pi + 1) < 0) {
                snprintf(err, errlen, "out of memory at frame %d", fi + 1);
                goto fail;
            }
        }
    }
    sodnf_json_destroy(d);
    return 0;
fail:
    sodnf_json_destroy(d);
    sodnf_bodies_free(out);
    return -1;
}
