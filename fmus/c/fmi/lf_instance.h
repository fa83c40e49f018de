/*
 * lf_instance.h - the FMI-version-neutral part of ligafab's Co-Simulation layer.
 *
 * One lf_instance per FMU instance: the model's struct lf_vars (addressed through the generated
 * table), the model's private state, the layer state machine, the clock and the logging
 * categories. lf_fmi2.c and lf_fmi3.c wrap it in their own structs (lf_instance first) and map the
 * standard's entry points and state masks onto these functions. Status values are those of
 * fmi2Status / fmi3Status (0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal).
 */
#ifndef LF_INSTANCE_H
#define LF_INSTANCE_H

#include <stddef.h>

#include "lf_model.h"
#include "lf_vars_table.h"

enum { LFI_OK = 0, LFI_WARNING = 1, LFI_DISCARD = 2, LFI_ERROR = 3, LFI_FATAL = 4 };

/* States of the layer (bit masks, so an entry point lists the states it is allowed in). */
enum {
    LFS_INSTANTIATED = 1 << 0,
    LFS_INIT = 1 << 1,         /* initialization mode */
    LFS_STEP = 1 << 2,         /* FMI 2 stepComplete, FMI 3 Step Mode */
    LFS_STEP_FAILED = 1 << 3,  /* FMI 2 stepFailed (a discarded doStep) */
    LFS_TERMINATED = 1 << 4,
    LFS_ERROR = 1 << 5         /* after any Error: only get (diagnosis), reset and free */
};

/* Logging categories (bit masks). */
enum {
    LFL_WARNING = 1 << 0, /* logStatusWarning */
    LFL_DISCARD = 1 << 1, /* logStatusDiscard */
    LFL_ERROR = 1 << 2,   /* logStatusError */
    LFL_FATAL = 1 << 3,   /* logStatusFatal */
    LFL_CALLS = 1 << 4,   /* logCalls: a trace of the main entry points */
    LFL_ALL = (1 << 5) - 1
};

struct lf_instance;
typedef void (*lf_emit_fn)(struct lf_instance *inst, int status, const char *category, const char *message);

typedef struct lf_instance {
    char *name;
    char *resource;
    int fmi_version;            /* 2 or 3 */
    int state;                  /* one LFS_* bit */
    unsigned log_mask;          /* enabled LFL_* categories */
    lf_emit_fn emit;            /* forwards a finished message to the importer */
    lf_logger model_logger;     /* handed to the model; env = this instance */
    void *model_state;          /* the model's private state (lf_model_create) */
    int created;                /* model_state holds a model created from the current values */
    int dirty;                  /* inputs/parameters changed since the outputs were computed */
    double t, t_start, t_stop;
    int stop_defined;
    double last_successful_time;
    int terminate_requested;
    void *vars;                 /* struct lf_vars, lf_vars_size bytes */
} lf_instance;

/* Allocate a zeroed block of `size` bytes (size >= sizeof(lf_instance)); NULL if out of memory. */
lf_instance *lf_inst_alloc(size_t size);
/* Fill a freshly allocated instance: check the token, copy name and resource, load start values.
 * The caller must have set inst->emit (and what it needs) first. Returns a status; on Error the
 * caller frees the instance with lf_inst_free and returns NULL to the importer. */
int lf_inst_init(lf_instance *inst, int fmi_version, const char *fn, const char *name, const char *token,
                 const char *resource, int logging_on);
void lf_inst_free(lf_instance *inst);

/* Formatted message in the category that belongs to `status` (OK -> logCalls). Returns status and,
 * for Error/Fatal, puts the instance into LFS_ERROR. */
int lf_inst_log(lf_instance *inst, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
int lf_inst_trace_enabled(const lf_instance *inst);

/* 1 if inst is in one of the `allowed` states; otherwise logs "fn: not allowed in state ..." and
 * moves to LFS_ERROR. */
int lf_inst_allowed(lf_instance *inst, int allowed, const char *fn);
const char *lf_inst_state_name(int state);

int lf_inst_set_debug_logging(lf_instance *inst, int on, size_t n, const char *const categories[],
                              const char *fn);

/* Get/set by value reference with the type, causality, variability and state checks. Booleans
 * are exchanged as int (0/1). */
int lf_inst_get_real(lf_instance *inst, const unsigned int vr[], size_t n, double values[], const char *fn);
int lf_inst_get_int(lf_instance *inst, const unsigned int vr[], size_t n, int values[], const char *fn);
int lf_inst_get_bool(lf_instance *inst, const unsigned int vr[], size_t n, int values[], const char *fn);
int lf_inst_set_real(lf_instance *inst, const unsigned int vr[], size_t n, const double values[], const char *fn);
int lf_inst_set_int(lf_instance *inst, const unsigned int vr[], size_t n, const int values[], const char *fn);
int lf_inst_set_bool(lf_instance *inst, const unsigned int vr[], size_t n, const int values[], const char *fn);
/* Error for a value reference of a type this FMU has no variables of (String, Float32, ...). */
int lf_inst_no_such_type(lf_instance *inst, const unsigned int vr[], size_t n, const char *type, const char *fn);

void lf_inst_setup(lf_instance *inst, double start, int stop_defined, double stop);
int lf_inst_enter_init(lf_instance *inst, const char *fn);
int lf_inst_exit_init(lf_instance *inst, const char *fn);
/* Advance from tc to tc + h. On Discard the state stays at tc (lf_model_step contract). */
int lf_inst_do_step(lf_instance *inst, double tc, double h, const char *fn);
int lf_inst_terminate(lf_instance *inst, const char *fn);
int lf_inst_reset(lf_instance *inst, const char *fn);
int lf_inst_unsupported(lf_instance *inst, const char *fn, const char *why);

#endif /* LF_INSTANCE_H */
