/* model.c - FixtureLag: lf_model contract over core.c (fixture for the FMI layer tests). */
#include <math.h>
#include <stdlib.h>

#include "lf_model.h"
#include "model_vars.h"
#include "core.h"

typedef struct {
    double y;
    int count;
} fx_state;

static double effective_u(const struct lf_vars *v)
{
    if (v->saturate && fabs(v->u) > v->u_max)
        return v->u > 0 ? v->u_max : -v->u_max;
    return v->u;
}

static void outputs(const fx_state *s, struct lf_vars *v)
{
    v->y = s->y;
    v->u2 = 2.0 * v->u;
    v->count = s->count;
    v->clipped = fabs(v->u) > v->u_max;
}

lf_status lf_model_create(void **state, struct lf_vars *v, const lf_logger *log)
{
    fx_state *s;
    lf_status st = LF_OK;
    *state = NULL;
    if (!(v->tau > 0.0))
        return lf_log(log, LF_ERROR, "tau = %g s must be > 0", v->tau);
    if (v->n_sub < 1)
        return lf_log(log, LF_ERROR, "n_sub = %d must be >= 1", v->n_sub);
    if (v->tau > 10.0)
        st = lf_log(log, LF_WARNING, "tau = %g s is above 10 s (100%% outside the tested range)", v->tau);
    s = malloc(sizeof *s);
    if (s == NULL)
        return lf_log(log, LF_ERROR, "out of memory");
    s->y = v->y0;
    s->count = 0;
    *state = s;
    outputs(s, v);
    return st;
}

lf_status lf_model_outputs(void *state, struct lf_vars *v, const lf_logger *log)
{
    (void)log;
    outputs(state, v);
    return LF_OK;
}

lf_status lf_model_step(void *state, struct lf_vars *v, double t, double h, const lf_logger *log)
{
    fx_state *s = state;
    double y = s->y, u = effective_u(v), hs = h / v->n_sub;
    int i;
    if (fabs(v->u) > 1e6)
        return lf_log(log, LF_DISCARD, "u = %g at t = %g is beyond 1e6", v->u, t);
    for (i = 0; i < v->n_sub; i++)
        y = fx_lag_step(y, u, v->k, v->tau, hs);
    s->y = y;
    s->count++;
    outputs(s, v);
    return LF_OK;
}

void lf_model_destroy(void *state)
{
    free(state);
}
