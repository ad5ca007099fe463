#ifndef SODNF_OFFLINE_JSON_H
#define SODNF_OFFLINE_JSON_H
/*
 * A small JSON reader for the importers (RFC 8259: objects, arrays,
 * strings with every escape, numbers, true, false, null). The whole text
 * becomes a tree of nodes held by one document; nodes are ints (the root
 * is 0), -1 means "none". Nesting deeper than SODNF_JSON_MAX_DEPTH and a
 * text of more than SODNF_JSON_MAX_NODES values are refused rather than
 * followed.
 */
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_JSON_MAX_DEPTH 64
#define SODNF_JSON_MAX_NODES 50000000

enum { SODNF_JSON_NULL, SODNF_JSON_FALSE, SODNF_JSON_TRUE, SODNF_JSON_NUMBER, SODNF_JSON_STRING,
       SODNF_JSON_ARRAY, SODNF_JSON_OBJECT };

typedef struct sodnf_json sodnf_json_t;

/* Parses text[0..len). NULL on error, with "line L, column C: what" in
 * err. The document owns copies of every string. */
sodnf_json_t *sodnf_json_parse(const char *text, size_t len, char *err, size_t errlen);
void sodnf_json_destroy(sodnf_json_t *d);

int sodnf_json_type(const sodnf_json_t *d, int node);
/* number of elements of an array or members of an object, else 0 */
int sodnf_json_count(const sodnf_json_t *d, int node);
/* the first element / member value, and the one after node (-1 at the end) */
int sodnf_json_first(const sodnf_json_t *d, int node);
int sodnf_json_next(const sodnf_json_t *d, int node);
/* the member value with this key (the first if repeated), or -1 */
int sodnf_json_get(const sodnf_json_t *d, int object, const char *key);
/* a member value's key (NULL for array elements) */
const char *sodnf_json_key(const sodnf_json_t *d, int node);
/* the value of a NUMBER (NaN otherwise) and of a STRING (NULL otherwise;
 * NUL-terminated, may hold NULs from \u0000: see sodnf_json_strlen) */
double sodnf_json_number(const sodnf_json_t *d, int node);
const char *sodnf_json_string(const sodnf_json_t *d, int node);
size_t sodnf_json_strlen(const sodnf_json_t *d, int node);
/* *out = a NUMBER node's value if finite: 0; else -1 (any other node) */
int sodnf_json_finite(const sodnf_json_t *d, int node, double *out);
/* the line of the text a node starts on (1-based), for messages */
int sodnf_json_line(const sodnf_json_t *d, int node);

#ifdef __cplusplus
}
#endif

#endif
