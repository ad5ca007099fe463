/* Azure Kinect / Orbbec body tracking JSON (sodnf/offline/bodyjson.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/json.h"


int sodnf_azure_read(const char *text, size_t len, double scale, sodnf_bodies_t *out, char *err,
                     size_t errlen)
{
    const sodnf_remap_t *set = sodnf_remap_get(SODNF_REMAP_AZURE);
    memset(out, 0, sizeof *out);
    out->set = set;
    char jerr[200];
    sodnf_json_t *d = sodnf_json_parse(text, len, jerr, sizeof jerr);
    if (!d) {
        snprintf(err, errlen, "not JSON: %s", jerr);
        return -1;
    }
    int names = sodnf_json_get(d, 0, "joint_names"), frames = sodnf_json_get(d, 0, "frames");
    if (sodnf_json_type(d, names) != SODNF_JSON_ARRAY || sodnf_json_type(d, frames) != SODNF_JSON_ARRAY) {
        snprintf(err, errlen, "no \"joint_names\" and \"frames\" arrays: not the body tracking offline "
                              "processor's layout");
        goto fail;
    }
    /* column c of joint_positions is the set's joint col[c] */
    int col[64], nc = 0, present[SODNF_REMAP_MAX] = {0};
    for (int e = sodnf_json_first(d, names); e >= 0; e = sodnf_json_next(d, e)) {
        const char *nm = sodnf_json_string(d, e);
        if (!nm) {
            snprintf(err, errlen, "joint_names: entry %d is not a string", nc + 1);
            goto fail;
        }
        int j = sodnf_remap_find(set, nm);
        if (j < 0 && !strcmp(nm, "SPINE_NAVAL")) /* spelt both ways in the wild */
            j = sodnf_remap_find(set, "SPINE_NAVEL");
        if (j < 0) {
            snprintf(err, errlen, "joint_names: '%.60s' is not one of the body tracking SDK's 32 joints "
                                  "(PELVIS, SPINE_NAVEL, ... EAR_RIGHT): another joint set",
                     nm);
            goto fail;
        }
        if (present[j]) {
            snprintf(err, errlen, "joint_names: %s appears twice", nm);
            goto fail;
        }
        if (nc >= 64) {
            snprintf(err, errlen, "joint_names: more than 64 names");
            goto fail;
        }
        present[j] = 1;
        col[nc++] = j;
    }
    sodnf_bodies_set_have(out, present);
    int fi = 0;
    int64_t last_t = INT64_MIN;
    for (int fr = sodnf_json_first(d, frames); fr >= 0; fr = sodnf_json_next(d, fr), fi++) {
        double ts;
        if (sodnf_json_finite(d, sodnf_json_get(d, fr, "timestamp_usec"), &ts) < 0 || fabs(ts) > 9e15) {
            snprintf(err, errlen, "frame %d (line %d): no numeric \"timestamp_usec\"", fi + 1,
                     sodnf_json_line(d, fr));
            goto fail;
        }
        int64_t t = (int64_t)llround(ts);
        if (t < last_t) {
            snprintf(err, errlen, "frame %d (line %d): timestamp_usec %lld goes back from %lld", fi + 1,
                     sodnf_json_line(d, fr), (long long)t, (long long)last_t);
            goto fail;
        }
        last_t = t;
        out->frames++;
        int bodies = sodnf_json_get(d, fr, "bodies");
        if (bodies >= 0 && sodnf_json_type(d, bodies) != SODNF_JSON_ARRAY) {
            snprintf(err, errlen, "frame %d: \"bodies\" is not an array", fi + 1);
            goto fail;
        }
        int nb = sodnf_json_count(d, bodies);
        if (!nb)
            out->empty_frames++;
        if (nb > out->max_bodies)
            out->max_bodies = nb;
        int bi = 0;
        for (int b = sodnf_json_first(d, bodies); b >= 0; b = sodnf_json_next(d, b), bi++) {
            double id;
            if (sodnf_json_finite(d, sodnf_json_get(d, b, "body_id"), &id) < 0 || id != floor(id) || fabs(id) > 9e15) {
                snprintf(err, errlen, "frame %d, body %d: no integer \"body_id\"", fi + 1, bi + 1);
                goto fail;
            }
            int jp = sodnf_json_get(d, b, "joint_positions");
            if (sodnf_json_count(d, jp) != nc || sodnf_json_type(d, jp) != SODNF_JSON_ARRAY) {
                snprintf(err, errlen, "frame %d, body %d: %d joint_positions, joint_names has %d", fi + 1,
                         bi + 1, sodnf_json_count(d, jp), nc);
                goto fail;
            }
            int conf = sodnf_json_get(d, b, "confidence_level");
            if (conf >= 0 && (sodnf_json_type(d, conf) != SODNF_JSON_ARRAY || sodnf_json_count(d, conf) != nc)) {
                snprintf(err, errlen, "frame %d, body %d: confidence_level is not one number per joint", fi + 1,
                         bi + 1);
                goto fail;
            }
            double pos[SODNF_REMAP_MAX][3] = {{0}};
            int st[SODNF_REMAP_MAX] = {0};
            int c = 0, cn = sodnf_json_first(d, conf);
            for (int p = sodnf_json_first(d, jp); p >= 0; p = sodnf_json_next(d, p), c++) {
                int j = col[c], ok = sodnf_json_type(d, p) == SODNF_JSON_ARRAY && sodnf_json_count(d, p) == 3;
                int a = 0;
                for (int v = sodnf_json_first(d, p); ok && v >= 0; v = sodnf_json_next(d, v), a++)
                    ok = sodnf_json_finite(d, v, &pos[j][a]) == 0 && fabs(pos[j][a]) < 1e9;
                if (!ok) {
                    snprintf(err, errlen, "frame %d, body %d: joint %s is not [x, y, z] in numbers", fi + 1,
                             bi + 1, set->names[j]);
                    goto fail;
                }
                for (a = 0; a < 3; a++)
                    pos[j][a] *= scale;
                st[j] = SODNF_JOINT_TRACKED;
                if (conf >= 0) {
                    double lv;
                    if (sodnf_json_finite(d, cn, &lv) < 0 || lv != floor(lv) || lv < 0 || lv > 3) {
                        snprintf(err, errlen, "frame %d, body %d: confidence_level of %s is not 0..3", fi + 1,
                                 bi + 1, set->names[j]);
                        goto fail;
                    }
                    st[j] = lv == 0 ? SODNF_JOINT_NOT_TRACKED : lv == 1 ? SODNF_JOINT_INFERRED : SODNF_JOINT_TRACKED;
                    cn = sodnf_json_next(d, cn);
                }
            }
            if (sodnf_bodies_put(out, (const double(*)[3])pos, st, t, (int64_t)id) < 0) {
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
