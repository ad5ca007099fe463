#ifndef SODNF_OFFLINE_CSV_H
#define SODNF_OFFLINE_CSV_H
/*
 * Readers of the files the tools exchange: centroid CSV (docs/model.md §9), vector
 * CSV (label, then n_obs values), label -> value maps. Each refuses a
 * malformed file with "path:line: what" and returns -1.
 */
#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sodnf_centroids {
    int n;
    int64_t *demo_index, *utime;
    char **label;
    int *valid;
    double *centre, *weighted, *peak;
    int *region_length, *field_size;
    int *place;              /* the online place id, -1: none (and in older tables) */
    double *novelty, *place_distance; /* NaN: undefined (and in older tables) */
    double *novelty_score;   /* NaN: undefined (a young field, and in older tables) */
    int *novel;              /* 1 novel, 0 not, -1 not said (older tables) */
    int old;                 /* the table is of the layout before place, novelty, place_distance */
    int unscored;            /* ... or of the one before novelty_score and novel */
    char *comments; /* the '#' lines, joined */
} sodnf_centroids_t;

/* The header rows of the two tables (the '#' lines go above them). */
#define SODNF_CENTROIDS_HEADER_V1 \
    "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size"
/* place: the daemon's online place id (-1 none); novelty: 1 - the
 * readout's cosine with the input, in [0, 2]; place_distance: peak widths
 * to the nearest place known before (empty: none yet). Older tables (V1)
 * still read. */
#define SODNF_CENTROIDS_HEADER_V2 SODNF_CENTROIDS_HEADER_V1 ",place,novelty,place_distance"
/* novelty_score: novelty in the spreads of the field's recent reads
 * (empty: a young field); novel: 1 or 0 (sodnf/novelty.h), empty when
 * not said (the writer's novel -1: an older daemon's message). V1 and V2
 * tables still read. */
#define SODNF_CENTROIDS_HEADER SODNF_CENTROIDS_HEADER_V2 ",novelty_score,novel"
#define SODNF_ANGLES_HEADER "utime,body_id,side,alpha,beta,gamma,eps,rho,phi,psi,valid_mask,reject"

/* The one writer of each table, beside its reader: one row, the label
 * quoted where it must be. Returns 0, or -1 if the stream has failed. */
int sodnf_centroids_write_row(FILE *f, int64_t demo_index, int64_t utime, const char *label,
                              int valid, double centre, double weighted, int region_length,
                              double peak, int field_size, int place, double novelty, double place_distance,
                              double novelty_score, int novel);
/* theta: radians, alpha beta gamma eps rho phi psi; written where reject is
 * "ok" and the bit of valid_mask is set, empty otherwise. */
int sodnf_angles_write_row(FILE *f, int64_t utime, int64_t body_id, int left,
                           const double theta[7], unsigned valid_mask, const char *reject);

int sodnf_centroids_read(const char *path, sodnf_centroids_t *c, char *err, size_t errlen);
void sodnf_centroids_free(sodnf_centroids_t *c);

typedef struct {
    int n, dim;
    char **label;
    float *x; /* n x dim */
} sodnf_vectors_t;

int sodnf_vectors_read(const char *path, sodnf_vectors_t *v, char *err, size_t errlen);
/* The vector table's writer: a header "label,v0,...,v{dim-1}", then one
 * row per vector (values as %.9g, enough to read back the same float).
 * 0, or -1 if the stream has failed. */
int sodnf_vectors_write_header(FILE *f, int dim);
int sodnf_vectors_write_row(FILE *f, const char *label, const float *x, int dim);
void sodnf_vectors_free(sodnf_vectors_t *v);

/* A map from labels to criterion values: "label,value" lines ('#' comments). */
typedef struct sodnf_labelmap {
    int n;
    char **key, **value; /* in the file's order */
    int *by_key;         /* indices sorted by key: lookups in O(log n) */
} sodnf_labelmap_t;

/* O(n log n) in the lines: a label twice is refused naming both lines. */
int sodnf_labelmap_read(const char *path, sodnf_labelmap_t *m, char *err, size_t errlen);
/* the value of label, or NULL; O(log n) */
const char *sodnf_labelmap_get(const sodnf_labelmap_t *m, const char *label);
void sodnf_labelmap_free(sodnf_labelmap_t *m);

/* Split one CSV line (no trailing newline) into at most max fields in
 * place, honouring RFC 4180 quotes. Returns the count, or -1 for a broken
 * quote. */
int sodnf_csv_split(char *line, char **fields, int max);

/* Write s as one CSV field, quoted (RFC 4180) if it holds a comma or a
 * quote; every control character (CR, LF, ESC, ...) is written '?', so
 * that no cell spans rows or reaches a terminal as a sequence. */
void sodnf_csv_put_string(FILE *f, const char *s);

/* A weights file: n_obs rows of n_som values (row i: weight i of every
 * field neuron), read into out[i + j n_obs] (column-major, as
 * sodnf_sol_set_weights takes it). The shape is checked row by row (a
 * transposed file is named as such), every value must be finite and at
 * most 1e3 in size, nothing may follow. 0, or -1 with "path:line: what". */
int sodnf_weights_read(const char *path, int n_obs, int n_som, float *out, char *err, size_t errlen);

/* s as a JSON string, quoted and escaped. */
void sodnf_json_put_string(FILE *f, const char *s);
/* s for a terminal: control characters replaced by '?', cut to cap - 1
 * bytes; returns buf. */
const char *sodnf_text_safe(const char *s, char *buf, size_t cap);

/* Index of s in names[0..*n), appended if new (names own copies). */
int sodnf_csv_intern(char ***names, int *n, const char *s);

/* The distinct non-empty labels of c in sorted order (natural order: "c2"
 * before "c10"), and each presentation's index into them (-1 for an empty
 * label). Returns the count; *names and *pop are malloc'd (*pop NULL:
 * out of memory). O(n log n) in the rows. */
int sodnf_label_populations(const sodnf_centroids_t *c, char ***names, int **pop);

/* What the populations of a table are (sodnf_centroids_populations). */
enum { SODNF_POP_LABELS = 0, SODNF_POP_ONLINE = 1, SODNF_POP_READOUT = 2 };

/* The populations a table is analysed by: its labels; in a table without
 * any label, the daemon's online places ("place N", in id order); in an
 * older unlabelled table (no place column), the places of the k-free
 * readout of all its valid centroids (sodnf_scores_ring_modes, kernel sd
 * width x the median region length, modes under floor x the highest
 * dropped: "place N" numbered from 0 round the ring). pop[t] is -1 for a
 * presentation in none. *by says which. Returns the count (0: none), or -1
 * without memory; *names and *pop are malloc'd (sodnf_csv_free_names). */
int sodnf_centroids_populations(const sodnf_centroids_t *c, double width, double floor, char ***names, int **pop,
                                int *by);
void sodnf_csv_free_names(char **names, int n);

#ifdef __cplusplus
}
#endif

#endif
