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

#endif
