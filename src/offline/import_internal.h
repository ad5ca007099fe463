#ifndef SODNF_IMPORT_INTERNAL_H
#define SODNF_IMPORT_INTERNAL_H
/*
 * What the readers of src/offline/import_*.c share, behind the public
 * interface of include/sodnf/offline/import.h (as LCM's providers sit
 * behind lcm_internal.h): the importer's state, the helpers every reader
 * calls, and one read function per format, which import.c lists in its
 * table of {name, suffix, read}. Not installed. The helpers' short names
 * are macros for sodnf_imp_* symbols: one library prefix on every symbol.
 */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "sodnf/arm.h"
#include "sodnf/error.h"
#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/bvh.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/import.h"
#include "sodnf/offline/remap.h"
#include "sodnf/outfile.h"

typedef sodnf_import_demo_t demo_t;
typedef sodnf_import_truth_t truth_t;
typedef sodnf_import_opts_t opts_t;

/* a segment of UTKinect's label file */
typedef struct {
    char seq[16], action[32];
    long first, last; /* -1: missing */
} seg_t;

struct sodnf_import {
    int format;
    opts_t o;
    sodnf_import_note_fn note;
    void *user;
    demo_t *d;
    int n, cap;
    sodnf_import_counts_t c;
    seg_t *segs; /* UTKinect's label file */
    int nseg;
    char *err; /* the current file's refusal goes here */
    size_t errlen;
    int oom;
};
typedef struct sodnf_import set_t;

/* ---- shared helpers (import.c) ---- */
#define REFUSE sodnf_imp_refuse
#define NOTE sodnf_imp_note
#define grow sodnf_imp_grow
#define add_demo sodnf_imp_add_demo
#define in_list sodnf_imp_in_list
#define check_facing sodnf_imp_check_facing
#define put_joint sodnf_imp_put_joint
#define all_zero sodnf_imp_all_zero
#define mark_zero sodnf_imp_mark_zero
#define list_dir sodnf_imp_list_dir
#define read_whole sodnf_imp_read_whole
#define file_label sodnf_imp_file_label
#define add_file_demo sodnf_imp_add_file_demo
/* the file's refusal (the first one said is the cause) and notes */
void REFUSE(set_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void NOTE(set_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void *grow(set_t *s, void *p, size_t n, size_t size);
demo_t *add_demo(set_t *s);
int in_list(const char *list, int v, const char *name);
void put_joint(sodnf_joints_frame_t *f, int j, double x, double y, double z, int8_t state, set_t *s);
int all_zero(const sodnf_joints_frame_t *f);
void mark_zero(sodnf_joints_frame_t *f, set_t *s);
int list_dir(const char *dir, const char *suffix, char ***out);
char *read_whole(set_t *s, const char *path, size_t *len);
void file_label(const opts_t *o, const char *path, demo_t *d);
int add_file_demo(const char *path, const opts_t *o, set_t *s, sodnf_joints_frame_t *fr, int n,
                  int64_t marker_body);

/* ---- what every reader's frames must mean (import_check.c) ---- */
#define check_frames sodnf_imp_check_frames
#define finish_file sodnf_imp_finish_file
#define arms_phrase sodnf_imp_arms_phrase
#define list_missing sodnf_imp_list_missing
int check_frames(set_t *s, int first_demo);
int finish_file(const char *path, const opts_t *o, set_t *s, int first_demo, const sodnf_joint_set_t *set,
                const int *have, const char *source, double format_unit, int cmu_named);
/* Every reader in a Kinect-like sensor's frame (Kinect v1/v2, OpenNI,
 * Azure: trackers that see a person from the front): a body that faces
 * away (a mirrored file: its arms would swap) is refused, suggesting
 * --flip-x. Not MediaPipe, which names a person's own left and right from
 * behind as well. 0 or -1. */
int check_facing(const char *path, const opts_t *o, set_t *s, int first_demo, const sodnf_joint_set_t *set);
const char *arms_phrase(int arm);
int list_missing(const sodnf_joint_set_t *set, const sodnf_remap_t *rm, int arm, const int *have, int with_axes,
                 char *out, size_t len);

/* ---- the readers, one per format (import_<format>.c) ---- */
#define read_labels sodnf_imp_read_labels
#define csv_file sodnf_imp_csv_file
int read_labels(const char *path, seg_t **out); /* UTKinect's label file: segments, or -1 */
int csv_file(const char *path, const opts_t *o, set_t *s); /* skeleton CSV with o's joint names */
/* Each reads one file into demonstrations of s (in the file's own unit
 * and axes, then finish_file): 0, or -1 with the refusal said. */
int sodnf_imp_read_msr(const char *path, set_t *s);
int sodnf_imp_read_utkinect(const char *path, set_t *s);
int sodnf_imp_read_csv(const char *path, set_t *s);
int sodnf_imp_read_bvh(const char *path, set_t *s);
int sodnf_imp_read_azure(const char *path, set_t *s);
int sodnf_imp_read_mediapipe(const char *path, set_t *s);
int sodnf_imp_read_kard(const char *path, set_t *s);

#endif
