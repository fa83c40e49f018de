/* core.c - FixtureLag physics (see core.h). */
#include <math.h>

#include "core.h"

double fx_lag_step(double y, double u, double k, double tau, double h)
{
    return k * u + (y - k * u) * exp(-h / tau);
}
