/*
 * lf_model.h - the contract between one ligafab model and the shared FMI 2.0 / 3.0 layer.
 *
 * Every model lives in fmus/c/models/<name>/ and consists of
 *   variables.yaml  the one variable table; the generator turns it into model_vars.h / model_vars.c
 *                   (struct lf_vars with one field per variable, the value-reference enum, the
 *                   table the FMI layer uses for get/set) and into modelDescription.xml;
 *   core.c/core.h   the physics as plain C functions of plain parameters (no FMI, no recipes);
 *                   the Python API (ctypes) calls these same functions;
 *   model.c         the adapter: implements the lf_model_* functions below on top of core.c.
 *
 * Units are SI everywhere. Status codes map one-to-one to fmi2Status / fmi3Status.
 */
#ifndef LF_MODEL_H
#define LF_MODEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    LF_OK = 0,
    LF_WARNING = 1,
    LF_DISCARD = 2,
    LF_ERROR = 3
} lf_status;

/* A sink for messages. `log` may be NULL (messages are dropped). The FMI layer forwards them to
 * the importer's logger; the Python API turns warnings into Python warnings and errors into
 * ValueError. */
typedef struct lf_logger {
    void (*log)(void *env, int status, const char *message);
    void *env;
} lf_logger;

/* printf-style message through `logger` (which may itself be NULL). Returns `status`, so a model
 * can write `return lf_log(log, LF_ERROR, "L = %g m must be > 0", L);`. Implemented in common/lf_log.c. */
lf_status lf_log(const lf_logger *logger, lf_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The worse of two statuses. */
static inline lf_status lf_worst(lf_status a, lf_status b) { return a > b ? a : b; }

/* ---- implemented by each model's model.c -------------------------------------------------
 * struct lf_vars is generated from variables.yaml (model_vars.h). The FMI layer owns one lf_vars
 * per instance, fills it with the start values, lets the importer set parameters and inputs, and
 * calls:
 */
struct lf_vars;

/* Exit of initialization mode: validate parameters (LF_ERROR with a message for non-physical
 * values, LF_WARNING for values the dissertation does not back), allocate the private state in
 * *state, set the initial state and compute the initial outputs in v. */
lf_status lf_model_create(void **state, struct lf_vars *v, const lf_logger *log);

/* Recompute the outputs from the state and the current inputs (called by the layer before a get
 * when inputs changed since the last computation: direct feedthrough). */
lf_status lf_model_outputs(void *state, struct lf_vars *v, const lf_logger *log);

/* Advance the state from t to t + h with the current inputs held, then compute the outputs.
 * Must be stable for any h > 0. LF_DISCARD leaves the state as it was at t. */
lf_status lf_model_step(void *state, struct lf_vars *v, double t, double h, const lf_logger *log);

/* Free the private state (NULL allowed). */
void lf_model_destroy(void *state);

#ifdef __cplusplus
}
#endif

#endif /* LF_MODEL_H */
