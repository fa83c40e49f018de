/* lf_instance.c - the FMI-version-neutral part of the Co-Simulation layer (see lf_instance.h). */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lf_instance.h"

/* A communication point is accepted if it is within this fraction of the step size of the FMU's
 * own clock (plus a few ulps of the time itself): relative, so microsecond steps work. */
#define LF_TIME_REL_TOL 1e-6

static const char *const CATEGORY_NAMES[] = {"logStatusWarning", "logStatusDiscard", "logStatusError",
                                             "logStatusFatal", "logCalls"};
#define N_CATEGORIES (sizeof CATEGORY_NAMES / sizeof CATEGORY_NAMES[0])

static const char *const TYPE_NAMES[] = {"Real", "Integer", "Boolean"};
static const char *const CAUSALITY_NAMES[] = {"parameter", "calculatedParameter", "input", "output", "local"};

static char *dup_string(const char *s)
{
    size_t n;
    char *copy;
    if (s == NULL)
        return NULL;
    n = strlen(s) + 1;
    copy = malloc(n);
    if (copy != NULL)
        memcpy(copy, s, n);
    return copy;
}

const char *lf_inst_state_name(int state)
{
    switch (state) {
    case LFS_INSTANTIATED: return "Instantiated";
    case LFS_INIT: return "InitializationMode";
    case LFS_STEP: return "StepMode";
    case LFS_STEP_FAILED: return "StepFailed";
    case LFS_TERMINATED: return "Terminated";
    case LFS_ERROR: return "Error";
    default: return "unknown";
    }
}

static unsigned category_bit(int status)
{
    switch (status) {
    case LFI_OK: return LFL_CALLS;
    case LFI_WARNING: return LFL_WARNING;
    case LFI_DISCARD: return LFL_DISCARD;
    case LFI_ERROR: return LFL_ERROR;
    default: return LFL_FATAL;
    }
}

static const char *category_name(int status)
{
    switch (status) {
    case LFI_OK: return "logCalls";
    case LFI_WARNING: return "logStatusWarning";
    case LFI_DISCARD: return "logStatusDiscard";
    case LFI_ERROR: return "logStatusError";
    default: return "logStatusFatal";
    }
}

static void vlog(lf_instance *inst, int status, const char *fmt, va_list args)
{
    char message[1024];
    if (inst->emit == NULL || !(inst->log_mask & category_bit(status)))
        return;
    vsnprintf(message, sizeof message, fmt, args);
    inst->emit(inst, status, category_name(status), message);
}

int lf_inst_log(lf_instance *inst, int status, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vlog(inst, status, fmt, args);
    va_end(args);
    if (status >= LFI_ERROR)
        inst->state = LFS_ERROR;
    return status;
}

int lf_inst_trace_enabled(const lf_instance *inst) { return (inst->log_mask & LFL_CALLS) != 0; }

/* The model's messages go out through the same channel, in the category of their status. */
static void model_log(void *env, int status, const char *message)
{
    lf_instance *inst = env;
    if (inst->emit != NULL && (inst->log_mask & category_bit(status)))
        inst->emit(inst, status, category_name(status), message);
}

lf_instance *lf_inst_alloc(size_t size)
{
    if (size < sizeof(lf_instance))
        return NULL;
    return calloc(1, size);
}

static void load_start_values(lf_instance *inst)
{
    size_t i;
    memset(inst->vars, 0, lf_vars_size);
    for (i = 0; i < lf_var_count; i++) {
        const lf_var_info *info = &lf_var_table[i];
        char *p = (char *)inst->vars + info->offset;
        if (!info->has_start)
            continue;
        if (info->type == LF_TYPE_REAL)
            *(double *)p = info->start;
        else
            *(int *)p = (int)info->start;
    }
}

static void destroy_model(lf_instance *inst)
{
    if (inst->model_state != NULL)
        lf_model_destroy(inst->model_state);
    inst->model_state = NULL;
    inst->created = 0;
}

int lf_inst_init(lf_instance *inst, int fmi_version, const char *fn, const char *name, const char *token,
                 const char *resource, int logging_on)
{
    inst->fmi_version = fmi_version;
    inst->log_mask = LFL_WARNING | LFL_DISCARD | LFL_ERROR | LFL_FATAL | (logging_on ? LFL_CALLS : 0u);
    inst->state = LFS_INSTANTIATED;
    inst->model_logger.log = model_log;
    inst->model_logger.env = inst;
    inst->name = dup_string(name != NULL ? name : "");
    inst->resource = dup_string(resource);
    inst->vars = calloc(1, lf_vars_size > 0 ? lf_vars_size : 1);
    if (inst->name == NULL || inst->vars == NULL || (resource != NULL && inst->resource == NULL))
        return lf_inst_log(inst, LFI_ERROR, "%s: out of memory", fn);
    if (name == NULL || name[0] == '\0')
        return lf_inst_log(inst, LFI_ERROR, "%s: instanceName must be a non-empty string", fn);
    if (token == NULL || strcmp(token, lf_instantiation_token) != 0)
        return lf_inst_log(inst, LFI_ERROR,
                           "%s: %s '%s' does not match this %s binary's '%s' (modelDescription.xml and binary "
                           "come from different builds)",
                           fn, fmi_version == 2 ? "GUID" : "instantiationToken", token ? token : "(null)",
                           lf_model_identifier, lf_instantiation_token);
    load_start_values(inst);
    inst->dirty = 1;
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: instance '%s' of %s (resources: %s)", fn, name, lf_model_identifier,
                    resource ? resource : "none");
    return LFI_OK;
}

void lf_inst_free(lf_instance *inst)
{
    if (inst == NULL)
        return;
    destroy_model(inst);
    free(inst->vars);
    free(inst->name);
    free(inst->resource);
    free(inst);
}

int lf_inst_allowed(lf_instance *inst, int allowed, const char *fn)
{
    if (inst->state & allowed)
        return 1;
    lf_inst_log(inst, LFI_ERROR, "%s: not allowed in state %s (illegal call sequence)", fn,
                lf_inst_state_name(inst->state));
    return 0;
}

int lf_inst_set_debug_logging(lf_instance *inst, int on, size_t n, const char *const categories[], const char *fn)
{
    size_t i, k;
    if (n == 0) {
        inst->log_mask = on ? LFL_ALL : (LFL_ERROR | LFL_FATAL);
        return LFI_OK;
    }
    if (categories == NULL)
        return lf_inst_log(inst, LFI_ERROR, "%s: categories is NULL with nCategories = %zu", fn, n);
    for (i = 0; i < n; i++) {
        unsigned bits = 0;
        if (categories[i] == NULL)
            return lf_inst_log(inst, LFI_ERROR, "%s: categories[%zu] is NULL", fn, i);
        if (strcmp(categories[i], "logAll") == 0)
            bits = LFL_ALL;
        for (k = 0; k < N_CATEGORIES; k++)
            if (strcmp(categories[i], CATEGORY_NAMES[k]) == 0)
                bits = 1u << k;
        if (bits == 0)
            return lf_inst_log(inst, LFI_ERROR,
                               "%s: unknown log category '%s' (allowed: logStatusWarning, logStatusDiscard, "
                               "logStatusError, logStatusFatal, logCalls, logAll)",
                               fn, categories[i]);
        if (on)
            inst->log_mask |= bits;
        else
            inst->log_mask &= ~bits;
    }
    return LFI_OK;
}

/* ---- values ---------------------------------------------------------------------------- */

static const lf_var_info *lookup(lf_instance *inst, unsigned int vr, int type, const char *fn)
{
    const lf_var_info *info;
    if (vr == 0 || vr > lf_var_count) {
        lf_inst_log(inst, LFI_ERROR, "%s: %s has no %s variable with value reference %u", fn,
                    lf_model_identifier, TYPE_NAMES[type], vr);
        return NULL;
    }
    info = &lf_var_table[vr - 1];
    if (info->type != type) {
        lf_inst_log(inst, LFI_ERROR, "%s: variable '%s' (vr %u) is %s, not %s", fn, info->name, vr,
                    TYPE_NAMES[info->type], TYPE_NAMES[type]);
        return NULL;
    }
    return info;
}

static int check_outputs_finite(lf_instance *inst, const char *fn)
{
    size_t i;
    for (i = 0; i < lf_var_count; i++) {
        const lf_var_info *info = &lf_var_table[i];
        if (info->type == LF_TYPE_REAL && info->causality != LF_CAUSALITY_PARAMETER &&
            info->causality != LF_CAUSALITY_INPUT) {
            double x = *(const double *)((const char *)inst->vars + info->offset);
            if (!isfinite(x))
                return lf_inst_log(inst, LFI_ERROR, "%s: the model computed a non-finite %s '%s' = %g at t = %.17g",
                                   fn, CAUSALITY_NAMES[info->causality], info->name, x, inst->t);
        }
    }
    return LFI_OK;
}

static int create_model(lf_instance *inst, const char *fn)
{
    int status;
    destroy_model(inst);
    status = (int)lf_model_create(&inst->model_state, (struct lf_vars *)inst->vars, &inst->model_logger);
    if (status >= LFI_DISCARD) {
        destroy_model(inst);
        return lf_inst_log(inst, LFI_ERROR, "%s: %s rejected its parameters or inputs (see the messages above)",
                           fn, lf_model_identifier);
    }
    inst->created = 1;
    inst->dirty = 0;
    return lf_worst(status, check_outputs_finite(inst, fn));
}

/* Make the calculated values current before a get. */
static int refresh(lf_instance *inst, const char *fn)
{
    int status;
    if (!inst->dirty)
        return LFI_OK;
    if (inst->state == LFS_INIT)
        return create_model(inst, fn);
    if (inst->state != LFS_STEP || !inst->created)
        return LFI_OK; /* after a failure or termination: report the values as they are */
    status = (int)lf_model_outputs(inst->model_state, (struct lf_vars *)inst->vars, &inst->model_logger);
    if (status >= LFI_DISCARD)
        return lf_inst_log(inst, LFI_ERROR, "%s: %s could not compute its outputs at t = %.17g", fn,
                           lf_model_identifier, inst->t);
    inst->dirty = 0;
    return lf_worst(status, check_outputs_finite(inst, fn));
}

static int readable(lf_instance *inst, const lf_var_info *info, const char *fn)
{
    if (inst->state == LFS_INSTANTIATED && !info->has_start)
        return lf_inst_log(inst, LFI_ERROR, "%s: %s '%s' has no value before initialization mode", fn,
                           CAUSALITY_NAMES[info->causality], info->name);
    return LFI_OK;
}

static int needs_refresh(const lf_var_info *info)
{
    return info->causality == LF_CAUSALITY_OUTPUT || info->causality == LF_CAUSALITY_LOCAL ||
           info->causality == LF_CAUSALITY_CALCULATED_PARAMETER;
}

static int writable(lf_instance *inst, const lf_var_info *info, const char *fn)
{
    int ok = 0;
    switch (info->causality) {
    case LF_CAUSALITY_PARAMETER:
        if (info->variability == LF_VARIABILITY_FIXED)
            ok = inst->state & (LFS_INSTANTIATED | LFS_INIT);
        else if (info->variability == LF_VARIABILITY_TUNABLE)
            ok = inst->state & (LFS_INSTANTIATED | LFS_INIT | LFS_STEP);
        break;
    case LF_CAUSALITY_INPUT:
        ok = inst->state & (LFS_INSTANTIATED | LFS_INIT | LFS_STEP);
        break;
    default:
        return lf_inst_log(inst, LFI_ERROR, "%s: '%s' is a %s and cannot be set", fn, info->name,
                           CAUSALITY_NAMES[info->causality]);
    }
    if (!ok)
        return lf_inst_log(inst, LFI_ERROR, "%s: %s %s '%s' cannot be set in state %s", fn,
                           info->variability == LF_VARIABILITY_FIXED ? "fixed" : "tunable",
                           CAUSALITY_NAMES[info->causality], info->name, lf_inst_state_name(inst->state));
    return LFI_OK;
}

static int arrays_missing(lf_instance *inst, const unsigned int vr[], const void *values, const char *fn)
{
    if (vr != NULL && values != NULL)
        return 0;
    lf_inst_log(inst, LFI_ERROR, "%s: NULL value reference or value array", fn);
    return 1;
}

/* Shared frame of the getters: checks every reference first, refreshes once if needed. */
static int get_common(lf_instance *inst, const unsigned int vr[], size_t n, const void *values, int type,
                      const char *fn)
{
    size_t i;
    int refresh_needed = 0, status = LFI_OK;
    if (n == 0 || arrays_missing(inst, vr, values, fn))
        return n == 0 ? LFI_OK : LFI_ERROR;
    for (i = 0; i < n; i++) {
        const lf_var_info *info;
        if (type == LF_TYPE_REAL && vr[i] == 0)
            continue; /* time */
        info = lookup(inst, vr[i], type, fn);
        if (info == NULL || readable(inst, info, fn) != LFI_OK)
            return LFI_ERROR;
        refresh_needed |= needs_refresh(info);
    }
    if (refresh_needed && inst->state != LFS_ERROR)
        status = refresh(inst, fn);
    return status;
}

int lf_inst_get_real(lf_instance *inst, const unsigned int vr[], size_t n, double values[], const char *fn)
{
    size_t i;
    int status = get_common(inst, vr, n, values, LF_TYPE_REAL, fn);
    if (status >= LFI_ERROR)
        return status;
    for (i = 0; i < n; i++)
        values[i] = vr[i] == 0 ? inst->t : *(const double *)((const char *)inst->vars + lf_var_table[vr[i] - 1].offset);
    return status;
}

static int get_intlike(lf_instance *inst, const unsigned int vr[], size_t n, int values[], int type, const char *fn)
{
    size_t i;
    int status = get_common(inst, vr, n, values, type, fn);
    if (status >= LFI_ERROR)
        return status;
    for (i = 0; i < n; i++)
        values[i] = *(const int *)((const char *)inst->vars + lf_var_table[vr[i] - 1].offset);
    return status;
}

int lf_inst_get_int(lf_instance *inst, const unsigned int vr[], size_t n, int values[], const char *fn)
{
    return get_intlike(inst, vr, n, values, LF_TYPE_INTEGER, fn);
}

int lf_inst_get_bool(lf_instance *inst, const unsigned int vr[], size_t n, int values[], const char *fn)
{
    return get_intlike(inst, vr, n, values, LF_TYPE_BOOLEAN, fn);
}

static int set_common(lf_instance *inst, const unsigned int vr[], size_t n, const void *values, int type,
                      const char *fn)
{
    size_t i;
    if (n == 0 || arrays_missing(inst, vr, values, fn))
        return n == 0 ? LFI_OK : LFI_ERROR;
    for (i = 0; i < n; i++) {
        const lf_var_info *info;
        if (type == LF_TYPE_REAL && vr[i] == 0)
            return lf_inst_log(inst, LFI_ERROR, "%s: 'time' (vr 0) is the independent variable and cannot be set",
                               fn);
        info = lookup(inst, vr[i], type, fn);
        if (info == NULL || writable(inst, info, fn) != LFI_OK)
            return LFI_ERROR;
        if (type == LF_TYPE_REAL && !isfinite(((const double *)values)[i]))
            return lf_inst_log(inst, LFI_ERROR, "%s: %s '%s' = %g is not a finite number", fn,
                               CAUSALITY_NAMES[info->causality], info->name, ((const double *)values)[i]);
    }
    return LFI_OK;
}

int lf_inst_set_real(lf_instance *inst, const unsigned int vr[], size_t n, const double values[], const char *fn)
{
    size_t i;
    int status = set_common(inst, vr, n, values, LF_TYPE_REAL, fn);
    if (status != LFI_OK)
        return status;
    for (i = 0; i < n; i++)
        *(double *)((char *)inst->vars + lf_var_table[vr[i] - 1].offset) = values[i];
    if (n > 0)
        inst->dirty = 1;
    return LFI_OK;
}

static int set_intlike(lf_instance *inst, const unsigned int vr[], size_t n, const int values[], int type,
                       const char *fn)
{
    size_t i;
    int status = set_common(inst, vr, n, values, type, fn);
    if (status != LFI_OK)
        return status;
    for (i = 0; i < n; i++)
        *(int *)((char *)inst->vars + lf_var_table[vr[i] - 1].offset) =
            type == LF_TYPE_BOOLEAN ? (values[i] != 0) : values[i];
    if (n > 0)
        inst->dirty = 1;
    return LFI_OK;
}

int lf_inst_set_int(lf_instance *inst, const unsigned int vr[], size_t n, const int values[], const char *fn)
{
    return set_intlike(inst, vr, n, values, LF_TYPE_INTEGER, fn);
}

int lf_inst_set_bool(lf_instance *inst, const unsigned int vr[], size_t n, const int values[], const char *fn)
{
    return set_intlike(inst, vr, n, values, LF_TYPE_BOOLEAN, fn);
}

int lf_inst_no_such_type(lf_instance *inst, const unsigned int vr[], size_t n, const char *type, const char *fn)
{
    if (n == 0)
        return LFI_OK;
    return lf_inst_log(inst, LFI_ERROR, "%s: %s has no %s variables (value reference %u)", fn, lf_model_identifier,
                       type, vr != NULL ? vr[0] : 0u);
}

/* ---- life cycle ------------------------------------------------------------------------ */

void lf_inst_setup(lf_instance *inst, double start, int stop_defined, double stop)
{
    inst->t_start = start;
    inst->t = start;
    inst->stop_defined = stop_defined;
    inst->t_stop = stop;
    inst->last_successful_time = start;
}

int lf_inst_enter_init(lf_instance *inst, const char *fn)
{
    if (!isfinite(inst->t_start))
        return lf_inst_log(inst, LFI_ERROR, "%s: start time %g is not finite", fn, inst->t_start);
    if (inst->stop_defined && !(inst->t_stop >= inst->t_start))
        return lf_inst_log(inst, LFI_ERROR, "%s: stop time %g is before the start time %g", fn, inst->t_stop,
                           inst->t_start);
    inst->state = LFS_INIT;
    inst->dirty = 1;
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: start time %.17g, stop time %s%.17g", fn, inst->t_start,
                    inst->stop_defined ? "" : "(undefined) ", inst->t_stop);
    return LFI_OK;
}

int lf_inst_exit_init(lf_instance *inst, const char *fn)
{
    int status = LFI_OK;
    if (inst->dirty || !inst->created)
        status = create_model(inst, fn);
    if (status >= LFI_ERROR)
        return status;
    inst->state = LFS_STEP;
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: %s initialized at t = %.17g", fn, lf_model_identifier, inst->t);
    return status;
}

int lf_inst_do_step(lf_instance *inst, double tc, double h, const char *fn)
{
    double tol;
    int status;
    if (!isfinite(tc) || !isfinite(h) || !(h > 0.0))
        return lf_inst_log(inst, LFI_ERROR,
                           "%s: communication point %g and step size %g must be finite, the step size > 0", fn, tc,
                           h);
    tol = LF_TIME_REL_TOL * h + 4.0 * DBL_EPSILON * fmax(fabs(tc), fabs(inst->t));
    if (fabs(tc - inst->t) > tol)
        return lf_inst_log(inst, LFI_ERROR,
                           "%s: currentCommunicationPoint %.17g is not the FMU's time %.17g (step size %g): the "
                           "master skipped or repeated an interval",
                           fn, tc, inst->t, h);
    if (inst->stop_defined && tc + h > inst->t_stop + tol)
        return lf_inst_log(inst, LFI_ERROR, "%s: the step to %.17g goes past the stop time %.17g", fn, tc + h,
                           inst->t_stop);
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: t = %.17g, h = %.17g", fn, tc, h);
    status = (int)lf_model_step(inst->model_state, (struct lf_vars *)inst->vars, tc, h, &inst->model_logger);
    if (status >= LFI_ERROR) {
        return lf_inst_log(inst, LFI_ERROR, "%s: %s failed in the step from t = %.17g to %.17g", fn,
                           lf_model_identifier, tc, tc + h);
    }
    if (status == LFI_DISCARD) {
        inst->t = tc;
        inst->last_successful_time = tc;
        inst->dirty = 1; /* the outputs are recomputed from the kept state before the next get */
        return lf_inst_log(inst, LFI_DISCARD, "%s: %s discarded the step from t = %.17g to %.17g (state kept at t)",
                           fn, lf_model_identifier, tc, tc + h);
    }
    inst->t = tc + h;
    inst->last_successful_time = inst->t;
    inst->dirty = 0;
    return lf_worst(status, check_outputs_finite(inst, fn));
}

int lf_inst_terminate(lf_instance *inst, const char *fn)
{
    inst->state = LFS_TERMINATED;
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: terminated at t = %.17g", fn, inst->t);
    return LFI_OK;
}

int lf_inst_reset(lf_instance *inst, const char *fn)
{
    destroy_model(inst);
    load_start_values(inst);
    inst->state = LFS_INSTANTIATED;
    inst->dirty = 1;
    inst->terminate_requested = 0;
    lf_inst_setup(inst, 0.0, 0, 0.0);
    if (lf_inst_trace_enabled(inst))
        lf_inst_log(inst, LFI_OK, "%s: reset to the start values", fn);
    return LFI_OK;
}

int lf_inst_unsupported(lf_instance *inst, const char *fn, const char *why)
{
    return lf_inst_log(inst, LFI_ERROR, "%s: not supported by %s (%s)", fn, lf_model_identifier, why);
}
