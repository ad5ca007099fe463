#ifndef SODNF_VERSION_H
#define SODNF_VERSION_H
/* The release of the library, its programs and its file formats (the
 * Makefile reads it from here for the shared libraries and .pc files). */
#define SODNF_VERSION "0.3.0"

#ifdef __cplusplus
extern "C" {
#endif

/* The version the library was built as: compare with SODNF_VERSION to
 * catch a program built against other headers. */
const char *sodnf_version(void);

#ifdef __cplusplus
}
#endif

#endif
