/*
 * Error kinds as codes (sodnf/error.h): their names and advice.
 */
#include "sodnf/error.h"

sodnf_err_kind_t sodnf_err_kind(int e)
{
    switch (e) {
    case SODNF_EDAMAGED: return SODNF_ERR_DAMAGED;
    case SODNF_EOTHER: return SODNF_ERR_OTHER;
    case ENOENT:
    case ENOTDIR: return SODNF_ERR_MISSING;
    case EACCES:
    case EPERM:
    case EROFS: return SODNF_ERR_ACCESS;
    case SODNF_ECONFIG: return SODNF_ERR_CONFIG;
    case EBUSY:
    case EAGAIN: return SODNF_ERR_BUSY;
    case EMFILE:
    case ENFILE:
    case ENOMEM:
    case ENOSPC:
    case EDQUOT:
    case EFBIG: return SODNF_ERR_RESOURCE;
    default: return SODNF_ERR_IO;
    }
}

const char *sodnf_err_kind_name(sodnf_err_kind_t k)
{
    static const char *const names[] = {"",           "damaged",        "made for another configuration",
                                        "missing",    "permission",     "resource limit",
                                        "I/O error",  "configuration",  "in use"};
    return k >= SODNF_ERR_DAMAGED && k <= SODNF_ERR_BUSY ? names[k] : "unknown";
}
