/*
 * A complete program on the installed libraries: read recordings of any
 * format sodnf-import knows, present each demonstration to the field, and
 * print where its peak formed and which place it fell in.
 *
 *   cc learn_from_files.c -o learn_from_files \
 *       $(pkg-config --cflags --libs sodnf-offline) \
 *       -Wl,-rpath,$(pkg-config --variable=libdir sodnf)
 *   ./learn_from_files bvh /usr/local/share/doc/sodnf/... or any file
 *
 * The rpath lets it find libsodnf*.so where `make install` put them
 * without LD_LIBRARY_PATH; `sudo ldconfig` after installing into a
 * directory ld.so.conf lists (/usr/local/lib on Debian) does the same for
 * every program.
 *
 * The frames go through sodnf_pipeline_frame between START and END
 * markers, exactly as sodnfd --replay feeds the log sodnf-import writes,
 * so the centres printed are the daemon's for the same files.
 */
#include <stdio.h>
#include <stdlib.h>

#include <sodnf/offline/import.h>
#include <sodnf/pipeline.h>
#include <sodnf/segment.h>

static void note(void *user_data, const char *line)
{
    (void)user_data;
    fprintf(stderr, "%s\n", line);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: learn_from_files FORMAT FILE...  (FORMAT: msr, utkinect, csv, bvh, azure, "
                        "mediapipe, kard)\n");
        return 2;
    }
    int format = sodnf_import_format_by_name(argv[1]);
    if (format < 0) {
        fprintf(stderr, "learn_from_files: '%s' is not a format\n", argv[1]);
        return 2;
    }
    char err[8192];
    sodnf_import_opts_t io;
    sodnf_import_opts_default(&io);
    sodnf_import_t *im = sodnf_import_create(format, &io, note, NULL, err, sizeof err);
    if (!im) {
        fprintf(stderr, "learn_from_files: %s\n", err);
        return 1;
    }
    for (int i = 2; i < argc; i++)
        if (sodnf_import_file(im, argv[i], err, sizeof err) < 0) {
            fprintf(stderr, "learn_from_files: %s\n", err);
            sodnf_import_destroy(im);
            return 1;
        }

    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    if (!pl) {
        fprintf(stderr, "learn_from_files: %s\n", err);
        sodnf_import_destroy(im);
        return 1;
    }
    /* one clock for the whole stream: each demonstration a second after
     * the last, as sodnf-import lays out its log */
    int64_t t = 1000000;
    sodnf_pipeline_out_t out;
    printf("label,centre,place,novelty\n");
    for (int k = 0; k < sodnf_import_num_demos(im); k++) {
        const sodnf_import_demo_t *d = sodnf_import_demo(im, k);
        if (!d->nf)
            continue;
        int64_t body = d->marker_body >= 0 ? d->marker_body : d->f[0].body_id;
        sodnf_pipeline_marker(pl, t, body, SODNF_SEGMENT_MARK_START, d->label, &out);
        for (int i = 0; i < d->nf; i++) {
            sodnf_joints_frame_t f = d->f[i];
            f.utime += t;
            sodnf_pipeline_frame(pl, &f, &out);
        }
        t += d->f[d->nf - 1].utime;
        sodnf_pipeline_marker(pl, t, body, SODNF_SEGMENT_MARK_END, "", &out);
        if (out.presented && out.centroid.valid)
            printf("%s,%.6f,%d,%.4f\n", d->label, out.centroid.centre, (int)out.place, out.novelty);
        else
            printf("%s,,,\n", d->label); /* no peak, or no vector (too short, nothing tracked) */
        t += 1000000;
    }
    sodnf_pipeline_finish(pl);
    sodnf_pipeline_destroy(pl);
    sodnf_import_destroy(im);
    return 0;
}
