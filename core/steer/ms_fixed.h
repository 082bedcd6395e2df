/* ms_fixed.h - fixed-point types and arithmetic of the steering path.
 *
 * One type per Q format (CMSIS-DSP style).  Units are part of the field names
 * of the structs that use them (angle_rad, speed_mps, ...).
 *
 *   ms_q29_t  Q2.29  int32, LSB 2^-29 (1.86e-9), range [-4, 4).
 *                    Angles in rad (+-229 deg) and dimensionless fractions
 *                    (steering demand in [-1, 1], blend factors, tan values
 *                    up to 76 deg).
 *   ms_q16_t  Q15.16 int32, LSB 2^-16 (1.53e-5), range [-32768, 32768).
 *                    Speeds in m/s, rates in rad/s, ratios that can exceed 4
 *                    (cotangents, w/l of eq. 5.5).
 *
 * Every operation saturates to the type's range instead of wrapping; the
 * ones that can saturate say so and report it through a flag or status
 * (never an in-band value).  Implemented in ms_fixed.c.
 *
 * Conventions of the functions below:
 *   - `bool *sat` is a sticky flag: set to true when the result saturated,
 *     left unchanged otherwise; it may be NULL when the caller does not care.
 *   - Products and quotients round to nearest, ties away from zero, so that
 *     f(-a, b) == -f(a, b) exactly (the steering core's mirror symmetry
 *     relies on it).
 *   - Errors are in LSB of the result's format and were measured against libm
 *     by tests/core/test_fixed.c over the whole input range (docs/steering.md).
 *
 * This header and ms_fixed.c use integer arithmetic only (no float, no
 * double): the objects compile with -mgeneral-regs-only -ffreestanding.
 */
#ifndef MS_FIXED_H
#define MS_FIXED_H

#include <stdbool.h>
#include <stdint.h>

typedef int32_t ms_q29_t;
typedef int32_t ms_q16_t;

#define MS_Q29_ONE ((ms_q29_t)0x20000000)  /* 1.0 in Q2.29 */
#define MS_Q16_ONE ((ms_q16_t)0x00010000)  /* 1.0 in Q15.16 */
#define MS_Q29_MAX INT32_MAX
#define MS_Q29_MIN INT32_MIN
#define MS_Q16_MAX INT32_MAX
#define MS_Q16_MIN INT32_MIN

#define MS_Q29_PI      ((ms_q29_t)1686629713)  /* pi in Q2.29 (rounded) */
#define MS_Q29_PI_2    ((ms_q29_t)843314857)   /* pi/2 in Q2.29, rounded to nearest (0.47 LSB above pi/2) */
/* pi/2 in Q2.29 rounded down: the largest angle that is not above pi/2, the
 * limit of every angle on the bus and of every mechanical stop. */
#define MS_Q29_PI_2_DOWN ((ms_q29_t)843314856)
_Static_assert(MS_Q29_PI_2_DOWN + 1 == MS_Q29_PI_2 && 2 * (int64_t)MS_Q29_PI_2 - 1 == MS_Q29_PI,
               "pi/2 = 843314856.53 LSB; pi = 1686629713.06 LSB");

/* Compile-time conversions for constant tables (integer constant expressions).
 * MS_Q29_MDEG: millidegrees -> rad in Q2.29, rounded to nearest (ties away
 * from zero); valid for |mdeg| <= 229000.  Same rounding as ms_q29_from_mdeg. */
#define MS_PI_Q39_ ((int64_t)1727108826179)   /* round(pi * 2^39) */
#define MS_Q29_MDEG(mdeg) ((ms_q29_t)((mdeg) < 0 \
    ? -((-(int64_t)(mdeg) * MS_PI_Q39_ + 92160000) / 184320000) \
    :  (( (int64_t)(mdeg) * MS_PI_Q39_ + 92160000) / 184320000)))
/* MS_Q16_MILLI: thousandths (e.g. mm/s, mrad/s) -> Q15.16, rounded; |x| < 2^31. */
#define MS_Q16_MILLI(x) ((ms_q16_t)((x) < 0 \
    ? -((-(int64_t)(x) * 65536 + 500) / 1000) \
    :  (( (int64_t)(x) * 65536 + 500) / 1000)))
/* MS_Q16_KMH_MILLI: thousandths of km/h -> m/s in Q15.16, rounded; x >= 0. */
#define MS_Q16_KMH_MILLI(x) ((ms_q16_t)(((int64_t)(x) * 65536 + 1800) / 3600))

/* Status of the operations that return one (division, tan). */
typedef enum {
    MS_FX_OK = 0,
    MS_FX_SATURATED,    /* the exact result lies outside the format: the result is clamped */
    MS_FX_DIV_ZERO      /* division by zero: the result is clamped to the numerator's sign */
} ms_fx_status;

/* ---- saturation and basic arithmetic --------------------------------- */

/* Clamp v to [INT32_MIN, INT32_MAX]; exact inside, sets *sat outside. */
int32_t ms_sat_i32(int64_t v, bool *sat);

/* a + b, saturating (any format, both operands in the same one). Exact. */
int32_t ms_add_sat(int32_t a, int32_t b, bool *sat);

/* a - b, saturating. Exact. */
int32_t ms_sub_sat(int32_t a, int32_t b, bool *sat);

/* -a, saturating (only INT32_MIN saturates). Exact. */
int32_t ms_neg_sat(int32_t a, bool *sat);

/* |a|, saturating (only INT32_MIN saturates). Exact. */
int32_t ms_abs_sat(int32_t a, bool *sat);

/* Q2.29 aliases of the above (same semantics). */
static inline ms_q29_t ms_q29_add_sat(ms_q29_t a, ms_q29_t b, bool *sat) { return ms_add_sat(a, b, sat); }
static inline ms_q29_t ms_q29_sub_sat(ms_q29_t a, ms_q29_t b, bool *sat) { return ms_sub_sat(a, b, sat); }
static inline ms_q16_t ms_q16_add_sat(ms_q16_t a, ms_q16_t b, bool *sat) { return ms_add_sat(a, b, sat); }
static inline ms_q16_t ms_q16_sub_sat(ms_q16_t a, ms_q16_t b, bool *sat) { return ms_sub_sat(a, b, sat); }

/* a * b in Q2.29, rounded (error <= 0.5 LSB), saturating outside [-4, 4). */
ms_q29_t ms_q29_mul_sat(ms_q29_t a, ms_q29_t b, bool *sat);

/* a * b in Q15.16, rounded (error <= 0.5 LSB), saturating. */
ms_q16_t ms_q16_mul_sat(ms_q16_t a, ms_q16_t b, bool *sat);

/* Q15.16 a times Q2.29 b -> Q15.16, rounded (error <= 0.5 LSB), saturating. */
ms_q16_t ms_q16_mul_q29_sat(ms_q16_t a, ms_q29_t b, bool *sat);

/* num / den in Q2.29 into *quot, rounded (<= 0.5 LSB); MS_FX_SATURATED or
 * MS_FX_DIV_ZERO with a clamped *quot when the quotient is not representable. */
ms_fx_status ms_q29_div(ms_q29_t num, ms_q29_t den, ms_q29_t *quot);

/* num / den in Q15.16 into *quot; same rules as ms_q29_div. */
ms_fx_status ms_q16_div(ms_q16_t num, ms_q16_t den, ms_q16_t *quot);

/* Arithmetic shift right of a signed 64-bit value by s (0..62) with rounding to
 * nearest, ties away from zero: round(v / 2^s); exact for every v except
 * INT64_MIN, which is treated as INT64_MIN + 1.  Inline: the codec rounds
 * every signal it encodes with it (shifts only: no 64-bit divide on a Cortex-M). */
static inline int64_t ms_rshift_round64(int64_t v, unsigned s)
{
    if (s == 0u)
        return v;
    /* Work on the magnitude so ties round away from zero symmetrically;
     * floor(m / 2^s) + bit (s-1) of m is round-half-up without the overflow
     * of m + 2^(s-1).  |INT64_MIN| does not exist: treat it as INT64_MIN + 1. */
    if (v == INT64_MIN)
        v = INT64_MIN + 1;
    int64_t m = v < 0 ? -v : v;
    int64_t r = (m >> s) + ((m >> (s - 1u)) & 1);
    return v < 0 ? -r : r;
}

/* ---- conversions ------------------------------------------------------ */

/* Millidegrees -> rad in Q2.29, rounded (<= 0.5 LSB); saturates beyond +-229183 mdeg. */
ms_q29_t ms_q29_from_mdeg(int32_t mdeg, bool *sat);

/* Rad in Q2.29 -> millidegrees, rounded to nearest (never saturates). */
int32_t ms_q29_to_mdeg(ms_q29_t rad);

/* Rad in Q2.29 -> microdegrees, rounded to nearest (never saturates: |x| < 229.2e6). */
int32_t ms_q29_to_udeg(ms_q29_t rad);

/* Thousandths -> Q15.16 (mm/s -> m/s, mrad/s -> rad/s), rounded; saturates beyond +-32768. */
ms_q16_t ms_q16_from_milli(int32_t milli, bool *sat);

/* Q15.16 -> thousandths, rounded (never saturates). */
int32_t ms_q16_to_milli(ms_q16_t x);

/* Q2.29 -> Q15.16, rounded (never saturates). */
ms_q16_t ms_q29_to_q16(ms_q29_t x);

/* Q15.16 -> Q2.29 (exact), saturating outside [-4, 4). */
ms_q29_t ms_q16_to_q29(ms_q16_t x, bool *sat);

/* ---- trigonometry (CORDIC, 32 iterations, 64-bit integer) -------------- */

/* sin and cos of any x_rad in Q2.29 ([-229, 229) deg), results in Q2.29 in [-1, 1];
 * worst error 1 LSB (1.9e-9).  Either output pointer may be NULL. */
void ms_fx_sincos(ms_q29_t x_rad, ms_q29_t *sin_out, ms_q29_t *cos_out);

/* sin(x_rad), Q2.29 in and out, any x; worst error 1 LSB. */
ms_q29_t ms_fx_sin(ms_q29_t x_rad);

/* cos(x_rad), Q2.29 in and out, any x; worst error 1 LSB. */
ms_q29_t ms_fx_cos(ms_q29_t x_rad);

/* tan(x_rad) into *tan_out, Q2.29; MS_FX_SATURATED with a clamped result where
 * |tan| >= 4 (|x| > 75.96 deg modulo pi).  Relative error <= 2^-29 + 1 LSB. */
ms_fx_status ms_fx_tan(ms_q29_t x_rad, ms_q29_t *tan_out);

/* atan(t), t in Q2.29 (|t| < 4), result rad in Q2.29; worst error 1 LSB. */
ms_q29_t ms_fx_atan(ms_q29_t t);

/* atan(t), t in Q15.16 (any value), result rad in Q2.29; worst error 1 LSB
 * (plus the input's own quantisation). */
ms_q29_t ms_fx_atan_q16(ms_q16_t t);

/* atan2(y, x) of two values in any common scale, rad in Q2.29 in [-pi, pi];
 * atan2(0, 0) = 0 and atan2(0, x<0) = pi as in C's atan2. Worst error 1 LSB. */
ms_q29_t ms_fx_atan2(int32_t y, int32_t x);

/* atan2 of 64-bit values, |y|, |x| <= 2^62 (larger values are clamped there);
 * same rules and accuracy as ms_fx_atan2. */
ms_q29_t ms_fx_atan2_i64(int64_t y, int64_t x);

#endif
