/*
 * core.h - the linear-motor drive (dissertation ch. 5.2, figs 5.2-5.7, eqs 5.1-5.7; trajectory of
 * ch. 3.6.2): required platform trajectory -> inverse kinematics -> commanded slider position ->
 * the triangular actuation currents of the four actuator sets of one motor.
 *
 * Mapping of the thesis's voltages to currents. The thesis drives each set with a triangular
 * voltage and defines Vm (impactor at the tooth root) and Vc (first contact); its fig 5.5 reads the
 * V-beam displacement as linear in that voltage. The timing of eqs 5.1-5.7 only uses the instants
 * at which a linear ramp crosses the two levels, so it holds for any signal level L that is ramped
 * linearly. Here L is a normalised drive level and the set current is
 *     I = I_m * L^(1/n),     L in [0, 1],
 * with I_m the current at which the set reaches the tooth root under the load (Vm) and I_c the
 * current at first contact (Vc), so L_c = (I_c / I_m)^n takes the place of Vc/Vm.
 *   n = 1: triangular currents (a constant-resistance set driven by the thesis's voltage triangle).
 *   n = 2: triangular Joule power I^2 R: the free displacement of a V-beam grows about as I^2, so
 *          this keeps the displacement (and the slider speed) close to linear in time as fig 5.5
 *          assumes, and it is what makes L_c <= 1/2 (Vm >= 2 Vc) reachable with current drive.
 *
 * Cycle phase. With f = v / t (the drive frequency, ch. 5.2.2) the number of cycles run is the
 * commanded slider travel over the tooth travel: psi = (x_cmd - x_cmd(0)) / t. Generating the
 * signals as functions of psi gives the frequency v/t at every speed of the trapezoidal profile,
 * and the partial last cycle (fig 5.8) for free: the signals stop at the fraction of a cycle the
 * last part of the travel needs and are held there (the locking state: the set that carried the
 * slider keeps its current). At psi = 0 sets 2 and 4 are at their seats (I_m) and sets 1 and 3
 * at first contact (I_c), which is the LinearMotor's default phases with x0 = x_cmd(0); a set in
 * the lock role comes in lock_delay cycles after its seat (below).
 *
 * Base triangle R(u), u = psi mod 1: rises 0 -> 1 over the duty D, falls back over 1 - D.
 * Eqs 5.1-5.7 fix the instants at which a driver's ramp (slope s) crosses first contact (Vc) and
 * the root (Vm); below Vc the set is clear of the flank and gives no force, and the thesis's drive
 * only has it return to 0 V in between. A V-beam lags its current by its thermal time constant
 * (eq 3.22): at D close to 1 the triangle falls to 0 and at once starts its next approach, and a
 * released set never cools back above the tooth-tip line (d < engagement gap) at a few Hz; its
 * vertical face then blocks the slider at the root. With rest_time > 0 a driver stays at 0 A for
 * rest_time (rest = rest_time f cycles, at most DR_REST_MAX of its approach 0 -> L_c) and then
 * ramps to L_c, reaching first contact at the same instant: duty, phase, period and hand-over
 * instants are unchanged. rest_time is the time the set takes to cool from its root deflection
 * to the engagement gap (ThermalActuator transient at 0 A).
 * Ideal case (eqs 5.1-5.7 with equal sets): D = 1 / (2 (1 - L_c)), phase 180 deg:
 *   L_1 = R(psi + L_c D)        L_2 = R(psi + L_c D + 1/2)   (forward drivers, fig 5.4)
 *   L_3 = R(L_c D - psi)        L_4 = R(D - psi)             (reverse drivers, fig 5.3)
 * The reverse sets' signals are the forward ones reversed in time (fig 5.2): running psi backward
 * gives the backward sequence of fig 5.3, in which sets 1 and 2 provide the lock motion, and in the
 * forward sequence with four pairs (fig 5.4) sets 3 and 4 lock. A lock set's reversed triangle has
 * its fast edge (the rise to I_m) just before the slider reaches that set's seated position; with
 * right-triangular teeth an impactor coming down then lands on the tip end of the flank and
 * pushes against the motion. So a lock set is held at 0 A over that fast edge and for lock_delay
 * cycles after the seat instant, then steps onto the slow side of the reversed triangle (the
 * previous lock set still controls the retreat meanwhile: its slow side lasts D > 1/2 cycles).
 * The delay lets a slider that trails its command (the yoke lag under load) pass the seat before
 * the lock set comes down; it is clipped to D_l - 1/2. A lock set is back-driven, so it carries the
 * load with almost no penetration: its own contact level I_c_lock (<= I_c; first contact with no
 * load) sets its duty D_l = 1/(2 (1 - (I_c_lock/I_m)^n)), so that at each hand-over it is exactly at
 * the flank and releases at once (with the drivers' loaded I_c it would hold the slider back by
 * the load lag, and the driver that just left its root would drop back into it).
 */
#ifndef DR_CORE_H
#define DR_CORE_H

#include <stddef.h>

#include "lf_model.h"
#include "../manipulator/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DR_MAX_WAYPOINTS 8
#define DR_REST_MAX 0.75  /* a driver rests at most this fraction of its approach to first contact */

/* Sequences (which sets are driven in which direction). */
enum {
    DR_SEQ_TWO_PAIRS = 0,      /* forward: sets 1, 2; backward: sets 3, 4; the others at 0 A */
    DR_SEQ_FOUR_PAIRS = 1,     /* all four sets in both directions (figs 5.3 and 5.4) */
    DR_SEQ_FOUR_BACKWARD = 2   /* forward with 1, 2 only; backward with all four (ch. 5.2.1) */
};

typedef struct dr_params {
    int n_waypoints;                    /* 1 .. DR_MAX_WAYPOINTS */
    double waypoints[3 * DR_MAX_WAYPOINTS]; /* platform points X, Y, Z (m), row-major */
    double durations[DR_MAX_WAYPOINTS - 1]; /* segment times (s) */
    double accel;                       /* trapezoid acceleration (m/s^2) */
    mp_mech mech;                       /* manipulator (only the geometry enters the IK) */
    int limb;                           /* 1 .. 3 */
    double tooth;                       /* tooth travel t (m) */
    double I_m, I_c;                    /* current at the tooth root / at first contact (A) */
    double I_c_lock;                    /* first contact of a lock set (no load) (A); negative or
                                         * above I_c: I_c (dr_lock_level) */
    double exponent;                    /* signal law n: I = I_m L^(1/n), n >= 1 */
    double lock_delay;                  /* cycles a lock set waits after its seat, [0, 0.5] */
    int sequence;                       /* DR_SEQ_* */
    double rest_time;                   /* time (s) a released driver stays at 0 A before its next
                                         * approach (at most DR_REST_MAX of it); 0: the triangle */
} dr_params;

/* Columns of one output row. */
enum {
    DR_OUT_I1 = 0,      /* I_1 .. I_4 (A) */
    DR_OUT_X_CMD = 4,   /* commanded slider position: inward displacement s = P0 - P_limb (m) */
    DR_OUT_V_CMD,       /* its rate (m/s) */
    DR_OUT_X, DR_OUT_Y, DR_OUT_Z,  /* commanded platform position (m) */
    DR_OUT_DIRECTION,   /* +1 forward, -1 backward, 0 holding */
    DR_OUT_F_DRIVE,     /* drive frequency |v_cmd| / t (Hz) */
    DR_OUT_PSI,         /* cycles run since t = 0 */
    DR_NOUT
};

/* Eqs 5.1-5.7: two adjacent sets of one direction with levels (Vm1, Vc1, slope s1) and
 * (Vm2, Vc2, s2): duty cycles of both signals, phase of signal 2 (deg) and the period AD (s).
 * Any of the outputs may be NULL. LF_ERROR when a level or slope is not positive/finite or the
 * signals cannot be built (CD < 0 in eq 5.5: signal 1 would have to restart before it ends). */
lf_status dr_duty_phase(double Vm1, double Vc1, double s1, double Vm2, double Vc2, double s2,
                        double *duty1, double *duty2, double *phase2_deg, double *period,
                        const lf_logger *log);

/* The ideal case (equal sets) with levels L_m = 1, L_c = (I_c/I_m)^n: duty = L_m / (2 (L_m - L_c)),
 * phase 180 deg; needs L_m >= 2 L_c (for n = 1: I_m >= 2 I_c). */
lf_status dr_ideal(double I_m, double I_c, double exponent, double *duty, double *phase_deg,
                   const lf_logger *log);

/* Drive frequency f = |v| / t (ch. 5.2.2). */
double dr_frequency(double v, double tooth);

/* The four set currents at cycle phase psi (see the header comment); dir is the direction of the
 * motion (+1 / -1; 0 is treated as +1): it chooses drivers and lock sets. Levels unchecked. */
void dr_currents(double psi, double I_m, double I_c, double I_c_lock, double exponent,
                 double lock_delay, double rest, int sequence, int dir, double I[4]);

/* The lock level used: I_c_lock, or I_c when I_c_lock is negative or above I_c. */
double dr_lock_level(double I_c, double I_c_lock);

/* dr_currents over n phases: I is n x 4; dir may be NULL (all +1). */
lf_status dr_currents_batch(size_t n, const double *psi, const int *dir, double I_m, double I_c,
                            double I_c_lock, double exponent, double lock_delay, double rest,
                            int sequence, double *I, const lf_logger *log);

/* Validate parameters (LF_ERROR naming the parameter). */
lf_status dr_check(const dr_params *p, const lf_logger *log);

/* Outputs at n times t (n x DR_NOUT). *last_dir carries the direction of the last motion between
 * calls (initialise to +1); times are processed in the order given. */
lf_status dr_evaluate(const dr_params *p, size_t n, const double *t, double *out, int *last_dir,
                      const lf_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* DR_CORE_H */
