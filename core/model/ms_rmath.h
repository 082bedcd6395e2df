/* ms_rmath.h - libm calls of the scalar type ms_real (double or float).
 *
 * The vehicle model calls these wrappers so that a -DMS_REAL_FLOAT build uses
 * the single-precision functions (sinf, ...) and never promotes to double.
 */
#ifndef MS_RMATH_H
#define MS_RMATH_H

#include <math.h>

#include "ms_real.h"

/* The libm function of ms_real's width: sinf for float, sin for double. */
#ifdef MS_REAL_FLOAT
#define MS_RMATH_(fn) fn##f
#else
#define MS_RMATH_(fn) fn
#endif
static inline ms_real ms_sin(ms_real x) { return MS_RMATH_(sin)(x); }
static inline ms_real ms_cos(ms_real x) { return MS_RMATH_(cos)(x); }
static inline ms_real ms_atan(ms_real x) { return MS_RMATH_(atan)(x); }
static inline ms_real ms_atan2(ms_real y, ms_real x) { return MS_RMATH_(atan2)(y, x); }
static inline ms_real ms_sqrt(ms_real x) { return MS_RMATH_(sqrt)(x); }
static inline ms_real ms_exp(ms_real x) { return MS_RMATH_(exp)(x); }
static inline ms_real ms_fabs(ms_real x) { return MS_RMATH_(fabs)(x); }

/* sin(x)/x for the small per-step yaw increment of the models (|x| < 0.05 in any sane use). */
static inline ms_real ms_sinc_small(ms_real x)
{
    ms_real x2 = x * x;
    return MS_R(1.0) - x2 / MS_R(6.0) + x2 * x2 / MS_R(120.0);
}

/* Finite test that works for both widths without relying on isfinite's macro promotion. */
static inline int ms_isfinite(ms_real x) { return isfinite(x) ? 1 : 0; }

static inline ms_real ms_min(ms_real a, ms_real b) { return a < b ? a : b; }
static inline ms_real ms_max(ms_real a, ms_real b) { return a > b ? a : b; }
static inline ms_real ms_clamp(ms_real x, ms_real lo, ms_real hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Compensated (Kahan) accumulation: *sum += x with the rounding error kept in
 * *comp.  Positions and heading are sums of ten thousands of small steps; in
 * single precision plain summation would drift by millimetres. */
static inline void ms_kahan_add(ms_real *sum, ms_real *comp, ms_real x)
{
    ms_real y = x - *comp;
    ms_real t = *sum + y;
    *comp = (t - *sum) - y;
    *sum = t;
}

#define MS_PI MS_R(3.14159265358979323846)
#define MS_G_MPS2 MS_R(9.80665)   /* standard gravity */

#endif
