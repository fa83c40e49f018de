/* model.c - Drive adapter: lf_model_* on top of core.c (dr_*); outputs are functions of time. */
#include <stdlib.h>

#include "lf_model.h"
#include "model_vars.h"
#include "core.h"

typedef struct dr_model {
    dr_params p;
    int last_dir;
    double duty, phase;
    double t;
} dr_model;

static void dr_read_params(const struct lf_vars *v, dr_params *p)
{
    p->n_waypoints = v->n_waypoints;
    p->waypoints[0] = v->X_0;
    p->waypoints[1] = v->Y_0;
    p->waypoints[2] = v->Z_0;
    p->waypoints[3] = v->X_1;
    p->waypoints[4] = v->Y_1;
    p->waypoints[5] = v->Z_1;
    p->waypoints[6] = v->X_2;
    p->waypoints[7] = v->Y_2;
    p->waypoints[8] = v->Z_2;
    p->waypoints[9] = v->X_3;
    p->waypoints[10] = v->Y_3;
    p->waypoints[11] = v->Z_3;
    p->waypoints[12] = v->X_4;
    p->waypoints[13] = v->Y_4;
    p->waypoints[14] = v->Z_4;
    p->waypoints[15] = v->X_5;
    p->waypoints[16] = v->Y_5;
    p->waypoints[17] = v->Z_5;
    p->waypoints[18] = v->X_6;
    p->waypoints[19] = v->Y_6;
    p->waypoints[20] = v->Z_6;
    p->waypoints[21] = v->X_7;
    p->waypoints[22] = v->Y_7;
    p->waypoints[23] = v->Z_7;
    p->durations[0] = v->T_0;
    p->durations[1] = v->T_1;
    p->durations[2] = v->T_2;
    p->durations[3] = v->T_3;
    p->durations[4] = v->T_4;
    p->durations[5] = v->T_5;
    p->durations[6] = v->T_6;
    p->accel = v->acceleration;
    /* the inverse kinematics needs the geometry only; the rest is table 3.2 (validated by
     * mp_geometry, unused here) */
    p->mech.L1 = v->L1;
    p->mech.L2 = v->L2;
    p->mech.L3 = v->L3;
    p->mech.Lg = v->Lg;
    p->mech.Lh = v->Lh;
    p->mech.a = v->a;
    p->mech.t_p = 30e-6;
    p->mech.gamma = v->gamma;
    p->mech.K_theta = 2.65;
    p->mech.E = 195e9;
    p->mech.I = 2500e-24;
    p->mech.m_p = 0.10776e-6;
    p->mech.m_c = 0.029783e-6;
    p->mech.m_s = 0.18001e-6;
    p->mech.g = 9.8;
    p->mech.phi[0] = v->phi1;
    p->mech.phi[1] = v->phi2;
    p->mech.phi[2] = v->phi3;
    p->limb = v->limb;
    p->tooth = v->tooth;
    p->I_m = v->I_m;
    p->I_c = v->I_c;
    p->I_c_lock = v->I_c_lock;
    p->exponent = v->exponent;
    p->lock_delay = v->lock_delay;
    p->sequence = v->sequence;
    p->rest_time = v->rest_time;
}

static lf_status dr_write(dr_model *m, struct lf_vars *v, double t, const lf_logger *log)
{
    double o[DR_NOUT];
    int last = m->last_dir;
    lf_status st = dr_evaluate(&m->p, 1, &t, o, &last, log);

    if (st >= LF_DISCARD) return st;
    m->last_dir = last;
    v->I_1 = o[DR_OUT_I1 + 0];
    v->I_2 = o[DR_OUT_I1 + 1];
    v->I_3 = o[DR_OUT_I1 + 2];
    v->I_4 = o[DR_OUT_I1 + 3];
    v->x_cmd = o[DR_OUT_X_CMD];
    v->v_cmd = o[DR_OUT_V_CMD];
    v->X_cmd = o[DR_OUT_X];
    v->Y_cmd = o[DR_OUT_Y];
    v->Z_cmd = o[DR_OUT_Z];
    v->direction = (int)o[DR_OUT_DIRECTION];
    v->f_drive = o[DR_OUT_F_DRIVE];
    v->psi = o[DR_OUT_PSI];
    v->duty = m->duty;
    v->phase = m->phase;
    return st;
}

lf_status lf_model_create(void **state, struct lf_vars *v, const lf_logger *log)
{
    dr_model *m;
    lf_status st;

    *state = NULL;
    m = calloc(1, sizeof *m);
    if (!m) return lf_log(log, LF_ERROR, "Drive: out of memory");
    dr_read_params(v, &m->p);
    st = dr_check(&m->p, log);
    if (st < LF_DISCARD) st = lf_worst(st, dr_ideal(m->p.I_m, m->p.I_c, m->p.exponent, &m->duty, &m->phase, log));
    if (st >= LF_DISCARD) {
        free(m);
        return LF_ERROR;
    }
    m->last_dir = +1;
    m->t = 0.0;
    st = lf_worst(st, dr_write(m, v, m->t, log));
    if (st >= LF_DISCARD) {
        free(m);
        return LF_ERROR;
    }
    *state = m;
    return st;
}

lf_status lf_model_outputs(void *state, struct lf_vars *v, const lf_logger *log)
{
    dr_model *m = state;
    return dr_write(m, v, m->t, log);
}

lf_status lf_model_step(void *state, struct lf_vars *v, double t, double h, const lf_logger *log)
{
    dr_model *m = state;
    int saved = m->last_dir;
    lf_status st = dr_write(m, v, t + h, log);

    if (st >= LF_DISCARD) {
        m->last_dir = saved;
        return st;
    }
    m->t = t + h;
    return st;
}

void lf_model_destroy(void *state) { free(state); }
