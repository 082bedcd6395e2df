/* ms_fxbridge.c - real <-> fixed point, see ms_fxbridge.h. */
#include "ms_fxbridge.h"

#include <math.h>

/* round(x * 2^bits), ties away from zero (lround), saturated to int32. */
static int32_t to_fixed(double x, double scale)
{
    const double q = x * scale;
    if (q != q)
        return 0;
    if (q >= 2147483647.0)
        return INT32_MAX;
    if (q <= -2147483648.0)
        return INT32_MIN;
    return (int32_t)lround(q);
}

ms_q29_t ms_q29_from_double(double x) { return to_fixed(x, 536870912.0); }

ms_q16_t ms_q16_from_double(double x) { return to_fixed(x, 65536.0); }
