#ifndef SODNF_OFFLINE_IMPORT_H
#define SODNF_OFFLINE_IMPORT_H
/*
 * Every recording format sodnf reads, behind one interface (docs/importing.md):
 * a reader is created for a format with options, given files one by one,
 * and holds the demonstrations they make (frames in the Kinect layout,
 * metres, Kinect camera axes, utime in microseconds from the
 * demonstration's first frame). sodnf-import is options, this, and the
 * LCM log writer; the fuzz targets call the same functions.
 *
 * Refusals: sodnf_import_file returns -1 and writes why into err (the file
 * and, where there is one, its line); the file's demonstrations are then
 * dropped, the reader's earlier ones kept. Notes (what a file holds, its
 * unit, lines dropped, the joint table) go to the note callback one line
 * at a time, without a trailing newline; lines of a table start with two
 * spaces. Defects that are handled rather than refused are counted
 * (sodnf_import_counts).
 *
 * Ownership: the reader owns its demonstrations; pointers from
 * sodnf_import_demo stay valid until the next sodnf_import_file or
 * sodnf_import_destroy.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/joints.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Times beyond this many seconds are refused (the log's clock is int64
 * microseconds). */
#define SODNF_IMPORT_MAX_SECONDS 1e9
/* Positions beyond this many metres from the sensor are refused: no tracker
 * sees that far, and float would turn 1e308 into infinity. */
#define SODNF_IMPORT_MAX_METRES 1000.0

typedef enum {
    SODNF_IMPORT_MSR = 0,       /* MSR Action3D aAA_sSS_eEE_skeleton3D.txt, one demonstration a file */
    SODNF_IMPORT_UTKINECT = 1,  /* UTKinect joints_sSS_eEE.txt with actionLabel.txt segments */
    SODNF_IMPORT_CSV = 2,       /* the generic CSV (Kinect v2/v1, OpenNI, MediaPipe names) */
    SODNF_IMPORT_BVH = 3,       /* BVH motion capture, one demonstration a file */
    SODNF_IMPORT_AZURE = 4,     /* Azure Kinect / Orbbec body tracking JSON */
    SODNF_IMPORT_MEDIAPIPE = 5, /* MediaPipe Pose world landmarks, JSON (or CSV: the CSV reader) */
    SODNF_IMPORT_KARD = 6,      /* KARD / OpenNI plain text: 15 lines "x y z" (mm) a frame */
    SODNF_IMPORT_FORMATS = 7
} sodnf_import_format_t;

/* Units of --units: auto, named ones, or unit_scale metres per unit. */
enum { SODNF_UNIT_AUTO, SODNF_UNIT_M, SODNF_UNIT_CM, SODNF_UNIT_MM, SODNF_UNIT_IN, SODNF_UNIT_CMU, SODNF_UNIT_SCALE };

typedef struct {
    double fps;            /* frames a second of formats without times (MSR 15, UTKinect 30, KARD 30); <= 0: the format's */
    int markers;           /* 1: demonstrations are marked (UTKinect: cut at the label file's segments) */
    int want_truth;        /* UTKinect without markers: keep the label file's segments as truth */
    int full_label;        /* MSR aNN_sSS_eEE, UTKinect ACTION_sSS_eEE instead of the action */
    char actions[512];     /* MSR/KARD action numbers "1-12,17", UTKinect action names; empty: all */
    char subjects[256];    /* subject numbers; empty: all */
    char labels[4096];     /* UTKinect: the label file (needed with markers or want_truth) */
    char joint_set[32];    /* CSV: kinect_v2, kinect_v1, openni, mediapipe; empty: from the header */
    int units;             /* SODNF_UNIT_*: AUTO takes the format's own, else the one the upper arm fits */
    double unit_scale;     /* metres per unit, with SODNF_UNIT_SCALE */
    int arm;               /* SODNF_ARM_*: whose joints must be there */
    int flip_x;            /* negate x (a tracker whose x points to the sensor's right) */
    double min_visibility; /* MediaPipe: below it a landmark is not tracked */
    const char *map;       /* BVH: a name map file, or NULL for the built-in namings */
    const char *tag;       /* BVH/Azure/MediaPipe/KARD: every demonstration's label; NULL: the file's name */
} sodnf_import_opts_t;

void sodnf_import_opts_default(sodnf_import_opts_t *o);

typedef struct {
    char label[32];
    int64_t t0, t1; /* us, relative to the demonstration's start */
} sodnf_import_truth_t;

typedef struct {
    int nf;
    sodnf_joints_frame_t *f;
    char label[1024], source[128];
    int64_t marker_body; /* the body_id markers carry (0: the followed body; -1: the first frame's) */
    int ntruth;
    sodnf_import_truth_t truth[16]; /* labelled segments inside an unmarked recording */
} sodnf_import_demo_t;

typedef struct {
    int files;            /* files read (refused ones not counted) */
    int zero_frames;      /* all-zero frames, sent as not tracked */
    int nan_joints;       /* non-finite coordinates, sent as not tracked */
    int dup_ids;          /* repeated or backward frame ids dropped */
    int skipped_segments; /* label segments with no frames */
} sodnf_import_counts_t;

typedef void (*sodnf_import_note_fn)(void *user_data, const char *line);

typedef struct sodnf_import sodnf_import_t;

/* The format's name ("msr", "utkinect", "csv", "bvh", "azure",
 * "mediapipe", "kard") and back (-1: none). */
const char *sodnf_import_format_name(int format);
int sodnf_import_format_by_name(const char *name);
/* The suffix a directory's files of this format end in. */
const char *sodnf_import_format_suffix(int format);

/* A selection list of actions or subjects: comma-separated numbers,
 * ranges FIRST-LAST (FIRST <= LAST, both >= 0) and, where names is set,
 * names (UTKinect's actions); no empty item. 0, or -1 with the first bad
 * item in err. Checked by sodnf_import_create too (a usage error for a
 * program: exit 2). */
int sodnf_import_list_check(const char *list, int names, char *err, size_t errlen);

/* Options are copied. UTKinect reads its label file here (NULL and err
 * when it has no segments). note may be NULL (notes dropped). On NULL,
 * errno is SODNF_ECONFIG when the options were refused (a selection list,
 * a selection the format cannot make, units), else the file's error. */
sodnf_import_t *sodnf_import_create(int format, const sodnf_import_opts_t *o, sodnf_import_note_fn note,
                                    void *user_data, char *err, size_t errlen);
void sodnf_import_destroy(sodnf_import_t *im);

/* Reads one file (not a directory: sodnf_import_list). 0: read (or not
 * selected by actions/subjects); -1: refused, err says why. */
int sodnf_import_file(sodnf_import_t *im, const char *path, char *err, size_t errlen);

/* The files of a directory this format reads, sorted by name; *out and
 * each name malloc'd (free both). -1 if the directory cannot be read. */
int sodnf_import_list(int format, const char *dir, char ***out);

int sodnf_import_num_demos(const sodnf_import_t *im);
const sodnf_import_demo_t *sodnf_import_demo(const sodnf_import_t *im, int i);
void sodnf_import_counts(const sodnf_import_t *im, sodnf_import_counts_t *c);

/* MSR Action3D's action names (a = 1..20), NULL outside. */
const char *sodnf_import_msr_action(int a);

#ifdef __cplusplus
}
#endif

#endif
