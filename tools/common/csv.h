#ifndef SODNF_TOOLS_CSV_H
#define SODNF_TOOLS_CSV_H
/*
 * Readers of the files the tools exchange: centroid CSV (SPEC 9), vector
 * CSV (label, then n_obs values), label -> value maps. Each refuses a
 * malformed file with "path:line: what" and returns -1.
 */
#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

typedef struct {
    int n;
    int64_t *demo_index, *utime;
    char **label;
    int *valid;
    double *centre, *weighted, *peak;
    int *region_length, *field_size;
    char *comments; /* the '#' lines, joined */
} centroids_t;

int centroids_read(const char *path, centroids_t *c, char *err, size_t errlen);
void centroids_free(centroids_t *c);

typedef struct {
    int n, dim;
    char **label;
    float *x; /* n x dim */
} vectors_t;

int vectors_read(const char *path, vectors_t *v, char *err, size_t errlen);
void vectors_free(vectors_t *v);

/* A map from labels to criterion values: "label,value" lines ('#' comments). */
typedef struct {
    int n;
    char **key, **value;
} labelmap_t;

int labelmap_read(const char *path, labelmap_t *m, char *err, size_t errlen);
/* the value of label, or NULL */
const char *labelmap_get(const labelmap_t *m, const char *label);
void labelmap_free(labelmap_t *m);

/* Split one CSV line (no trailing newline) into at most max fields in
 * place, honouring RFC 4180 quotes. Returns the count, or -1 for a broken
 * quote. */
int csv_split(char *line, char **fields, int max);

/* Write s as one CSV field, quoted (RFC 4180) if it holds a comma, a quote
 * or a line break. */
void csv_put_string(FILE *f, const char *s);

/* Index of s in names[0..*n), appended if new (names own copies). */
int intern(char ***names, int *n, const char *s);

/* The distinct non-empty labels of c in sorted order (natural order: "c2"
 * before "c10"), and each presentation's index into them (-1 for an empty
 * label). Returns the count; *names and *pop are malloc'd. */
int label_populations(const centroids_t *c, char ***names, int **pop);
void free_names(char **names, int n);

#endif
