/* Any bytes as each file the programs read: config files, checkpoints,
 * vector statistics, centroid CSVs, vector CSVs, label maps, weights
 * files and LCM event logs (the project's reader, with and without
 * skipping damage); a first byte of 240..243 selects the importers'
 * readers of BVH (with its name maps), Azure Kinect and MediaPipe JSON;
 * 244..250 the import interface (sodnf/offline/import.h) on a file of each
 * format (MSR, UTKinect unmarked, CSV, BVH, Azure, MediaPipe, KARD), as
 * sodnf-import reads it; 251 the decoders of the daemon's output messages
 * (what the logger and sodnf-view take from the network: status of both
 * layouts, centroids of every layout, place tables, predictions). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/bvh.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/import.h"
#include "sodnf/checkpoint.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/pipeline.h"

static sodnf_pipeline_t *pl;
static char path[64];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    if (!pl) {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 16;
        p.vec.M = 4;
        pl = sodnf_pipeline_create(&p, err, sizeof err);
        snprintf(path, sizeof path, "/tmp/sodnf_fuzz_%d", (int)getpid());
    }
    if (size < 1)
        return 0;
    if (data[0] >= 240 && data[0] <= 243) {
        const char *text = (const char *)data + 1;
        size_t len = size - 1;
        sodnf_bodies_t B;
        if (data[0] == 240 || data[0] == 243) {
            sodnf_bvh_t *b = sodnf_bvh_parse(text, len, err, sizeof err);
            if (b) {
                sodnf_bvh_map_t m;
                if (sodnf_bvh_map_builtin(b, data[0] & 1, &m, err, sizeof err) == 0 && sodnf_bvh_num_frames(b) > 0) {
                    static double pos[SODNF_BVH_MAX_JOINTS][3];
                    sodnf_joints_frame_t fr;
                    sodnf_bvh_frame(b, &m, sodnf_bvh_num_frames(b) - 1, 0.01, pos, &fr);
                }
                /* the same bytes as a map file for this hierarchy */
                char *t = malloc(len + 1);
                if (t) {
                    memcpy(t, text, len);
                    t[len] = 0;
                    sodnf_bvh_map_t m;
                    sodnf_bvh_map_parse(b, t, &m, err, sizeof err);
                    free(t);
                }
                sodnf_bvh_destroy(b);
            }
        } else if (data[0] == 241) {
            if (sodnf_azure_read(text, len, 0.001, &B, err, sizeof err) == 0)
                sodnf_bodies_free(&B);
        } else if (sodnf_mediapipe_read(text, len, 1, 0.5, &B, err, sizeof err) == 0)
            sodnf_bodies_free(&B);
        return 0;
    }
    if (data[0] == 251) {
        const void *m = data + 1;
        int len = (int)(size - 1 > (1 << 20) ? 1 << 20 : size - 1);
        sodnf_status_t st;
        if (sodnf_msg_decode_status(m, len, &st) == SODNF_MSG_OK)
            sodnf_status_t_decode_cleanup(&st);
        sodnf_centroid_t c;
        if (sodnf_msg_decode_centroid_any(m, len, &c, NULL) == SODNF_MSG_OK)
            sodnf_centroid_t_decode_cleanup(&c);
        sodnf_place_table_t pt;
        if (sodnf_msg_decode_places(m, len, &pt) == SODNF_MSG_OK)
            sodnf_place_table_t_decode_cleanup(&pt);
        sodnf_prediction_t pr;
        if (sodnf_msg_decode_prediction(m, len, &pr) == SODNF_MSG_OK)
            sodnf_prediction_t_decode_cleanup(&pr);
        return 0;
    }
    if (data[0] >= 244 && data[0] <= 250) {
        static const char *names[] = {"a01_s01_e01_skeleton3D.txt", "joints_s01_e01.txt", "x.csv", "x.bvh",
                                      "x.json", "x.json", "a15_s01_e01_realworld.txt"};
        int fmt = data[0] - 244;
        char fp[128];
        snprintf(fp, sizeof fp, "%s_%s", path, names[fmt]);
        /* the readers take the name's pattern from its last component */
        char *slash = strrchr(fp, '/');
        memmove(slash + 1, slash + 1 + strlen(slash + 1) - strlen(names[fmt]), strlen(names[fmt]) + 1);
        FILE *f = fopen(fp, "wb");
        if (!f)
            return 0;
        fwrite(data + 1, 1, size - 1, f);
        fclose(f);
        sodnf_import_opts_t o;
        sodnf_import_opts_default(&o);
        o.markers = 0;
        sodnf_import_t *im = sodnf_import_create(fmt, &o, NULL, NULL, err, sizeof err);
        if (im) {
            sodnf_import_file(im, fp, err, sizeof err);
            sodnf_import_destroy(im);
        }
        unlink(fp);
        return 0;
    }
    FILE *f = fopen(path, "wb");
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    switch (data[0] % 8) {
    case 0: {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
        sodnf_pipeline_config_groups(&p, g);
        sodnf_config_load_file(g, SODNF_PIPELINE_GROUPS, path, err, sizeof err);
        break;
    }
    case 1:
        sodnf_checkpoint_load(path, pl, 1, NULL, NULL, err, sizeof err);
        break;
    case 2:
        sodnf_vector_load_stats(sodnf_pipeline_vector(pl), path, err, sizeof err);
        break;
    case 3: {
        sodnf_centroids_t c;
        if (sodnf_centroids_read(path, &c, err, sizeof err) == 0)
            sodnf_centroids_free(&c);
        break;
    }
    case 4: {
        sodnf_vectors_t v;
        if (sodnf_vectors_read(path, &v, err, sizeof err) == 0)
            sodnf_vectors_free(&v);
        break;
    }
    case 6: {
        static float w[12 * 16];
        sodnf_weights_read(path, 12, 16, w, err, sizeof err);
        break;
    }
    case 7:
        for (int skip = 0; skip < 2; skip++) {
            sodnf_log_reader_t *r = sodnf_log_open(path, skip, err, sizeof err);
            sodnf_log_event_t ev;
            while (r && sodnf_log_next(r, &ev, err, sizeof err) > 0)
                ;
            sodnf_log_close(r);
        }
        break;
    default: {
        sodnf_labelmap_t m;
        if (sodnf_labelmap_read(path, &m, err, sizeof err) == 0)
            sodnf_labelmap_free(&m);
        break;
    }
    }
    return 0;
}
