/* core.h - FixtureLag physics: the exact step of a first-order lag (test fixture of the FMI layer). */
#ifndef FIXTURE_LAG_CORE_H
#define FIXTURE_LAG_CORE_H

#include "lf_model.h"

/* y after time h with input u held: k*u + (y - k*u) * exp(-h/tau). */
double fx_lag_step(double y, double u, double k, double tau, double h);

#endif
