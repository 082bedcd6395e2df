/* ms_fxbridge.h - the one host-side bridge between real numbers and the
 * steering path's fixed-point formats (core/steer/ms_fixed.h).
 *
 * Everything on the desktop and Linux side that hands a real value to the
 * integer core, or reads one back (the maneuvers' demands and speeds, the
 * plant, steerd's log), converts here, with the core's rounding: to nearest,
 * ties away from zero (as ms_rshift_round64), saturating at the format's range.
 */
#ifndef MS_FXBRIDGE_H
#define MS_FXBRIDGE_H

#include "ms_fixed.h"
#include "ms_real.h"

/* x (rad or a fraction) in Q2.29, rounded to nearest, ties away from zero;
 * saturates beyond [-4, 4) (NaN gives 0). */
ms_q29_t ms_q29_from_double(double x);

/* x (m/s or rad/s) in Q15.16, rounded to nearest, ties away from zero;
 * saturates beyond [-32768, 32768) (NaN gives 0). */
ms_q16_t ms_q16_from_double(double x);

/* Q2.29 -> double (exact). */
static inline double ms_q29_to_double(ms_q29_t q) { return (double)q / 536870912.0; }

/* Q15.16 -> double (exact). */
static inline double ms_q16_to_double(ms_q16_t q) { return (double)q / 65536.0; }

/* Q2.29 angle to rad in the model's scalar type (exact in double, rounded in float). */
static inline ms_real ms_q29_to_real(ms_q29_t q) { return (ms_real)q / (ms_real)(1 << 29); }

#endif
