/**
 * @file viv/common.h
 * @brief What every libviv module shares: version, status codes, logging.
 *
 * Conventions used throughout libviv:
 *  - Every fallible function returns an `int` status: 0 on success, a
 *    negative `VIV_E...` code on failure.  `viv_strerror()` names a code.
 *  - Handles are opaque.  Every `*_new` has a `*_free` that accepts NULL.
 *    A handle keeps a human-readable message for its last error, read
 *    with the module's `*_errmsg()` call.
 *  - A function that fails leaves its handle and outputs unchanged.
 *  - The library never prints, exits or aborts and keeps no mutable global
 *    state: separate handles may be used from separate threads at once.
 */
#ifndef VIV_COMMON_H
#define VIV_COMMON_H

#ifdef __cplusplus
extern "C" {
#endif

/** @name Version of these headers (compile time). */
/**@{*/
#define VIV_VERSION_MAJOR 0
#define VIV_VERSION_MINOR 1
#define VIV_VERSION_PATCH 0
/** `MAJOR * 10000 + MINOR * 100 + PATCH`. */
#define VIV_VERSION_NUMBER \
    (VIV_VERSION_MAJOR * 10000 + VIV_VERSION_MINOR * 100 + VIV_VERSION_PATCH)
/**@}*/

/** Marks the library's exported functions (everything else is hidden). */
#if defined(VIV_BUILDING_LIBRARY) && defined(__GNUC__)
#define VIV_API __attribute__((visibility("default")))
#else
#define VIV_API
#endif

/** Status codes.  The numbers are part of the ABI and never change. */
enum viv_status {
    VIV_OK = 0,           /**< success */
    VIV_EINVAL = -1,      /**< invalid argument (NULL, NaN, out of range, unknown name) */
    VIV_ENOMEM = -2,      /**< out of memory */
    VIV_ESTEP = -3,       /**< step size fell below the minimum step */
    VIV_EMAXSTEPS = -4,   /**< maximum number of steps reached */
    VIV_ENONFINITE = -5,  /**< a state, derivative or value became NaN or Inf */
    VIV_ECALLBACK = -6,   /**< a user callback returned an error */
    VIV_EIO = -7,         /**< a file could not be opened, read or written */
    VIV_EFORMAT = -8,     /**< a file or string is malformed */
    VIV_EBUDGET = -9,     /**< a size or evaluation budget would be exceeded */
    VIV_ESTATE = -10,     /**< the call is not valid in the handle's current state */
    VIV_ENOTIMPL = -11    /**< a feature is not available in this build */
};

/** Runtime version of the library, e.g. "0.1.0". */
VIV_API const char *viv_version_string(void);

/** Runtime version number, same encoding as #VIV_VERSION_NUMBER. */
VIV_API int viv_version_number(void);

/**
 * A short, constant English name of a status code ("invalid argument").
 * Unknown codes give "unknown error".  Never returns NULL.
 */
VIV_API const char *viv_strerror(int code);

/** Severity of a log message. */
enum viv_log_level {
    VIV_LOG_ERROR = 0,
    VIV_LOG_WARNING = 1,
    VIV_LOG_INFO = 2,
    VIV_LOG_DEBUG = 3
};

/**
 * A log callback: the library's only way to tell the host anything besides
 * return codes.  `message` is valid during the call only.  Handles that
 * produce diagnostics have a `*_set_log` call taking one of these.
 */
typedef void (*viv_log_fn)(int level, const char *message, void *user);

#ifdef __cplusplus
}
#endif

#endif /* VIV_COMMON_H */
