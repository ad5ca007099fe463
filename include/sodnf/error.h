#ifndef SODNF_ERROR_H
#define SODNF_ERROR_H
/*
 * What kind of failure a -1 was, so that a program's advice fits the
 * cause (a resource limit is never "use --fresh"). Functions whose header
 * says "errno says the kind" leave, on -1, either the system's errno (the
 * file could not be opened, read or written: ENOENT, EACCES, EMFILE,
 * ENOMEM, EIO, ...) or one of the two content codes below. The message in
 * err is for people; the kind is for code.
 */
#include <errno.h>

#ifdef __cplusplus
extern "C" {
#endif

/* content refused: damaged, truncated, or not this format */
#define SODNF_EDAMAGED EBADMSG
/* content sound but made for something else (another configuration) */
#define SODNF_EOTHER EINVAL
/* a parameter value or combination refused: the caller's configuration */
#define SODNF_ECONFIG EDOM

typedef enum {
    SODNF_ERR_DAMAGED = 1, /* SODNF_EDAMAGED */
    SODNF_ERR_OTHER,       /* SODNF_EOTHER */
    SODNF_ERR_MISSING,     /* ENOENT, ENOTDIR */
    SODNF_ERR_ACCESS,      /* EACCES, EPERM, EROFS */
    SODNF_ERR_RESOURCE,    /* EMFILE, ENFILE, ENOMEM, EAGAIN, ENOSPC, EDQUOT, EFBIG */
    SODNF_ERR_IO,          /* anything else: EIO, EISDIR, ... */
    SODNF_ERR_CONFIG,      /* SODNF_ECONFIG */
    SODNF_ERR_BUSY         /* EBUSY, EWOULDBLOCK: held by another process */
} sodnf_err_kind_t;

sodnf_err_kind_t sodnf_err_kind(int errnum);
/* "damaged", "made for another configuration", "missing", "permission",
 * "resource limit", "I/O error", "configuration", "in use" */
const char *sodnf_err_kind_name(sodnf_err_kind_t k);

#ifdef __cplusplus
}
#endif

#endif
