/* fixed_ref.h - the CORDIC and division of core/steer/ms_fixed.c as they were before
 * the Cortex-M speed-up (issue 15), frozen here as the reference the current
 * code must equal bit for bit (tests/core/test_fixed.c, test_bitexact_*).
 * Rolled loops, one-bit normalisation steps and the generic 64-bit division:
 * a different implementation of the same arithmetic.  Do not "fix" this file:
 * it is the definition the golden vectors were generated with.
 */
#ifndef FIXED_REF_H
#define FIXED_REF_H

#include <stdbool.h>
#include <stdint.h>

static const int64_t ref_atan_q60[32] = {
    905502432259640355LL, 534549298976576474LL, 282441168888798124LL, 143371547418228444LL,
    71963988336308046LL,  36017075762092179LL,  18012932708689205LL,  9007016009513623LL,
    4503576721087964LL,   2251796950380271LL,   1125899548928887LL,   562949908682076LL,
    281474971118251LL,    140737487656277LL,    70368744090283LL,     35184372077909LL,
    17592186043051LL,     8796093022037LL,      4398046511083LL,      2199023255549LL,
    1099511627776LL,      549755813888LL,       274877906944LL,       137438953472LL,
    68719476736LL,        34359738368LL,        17179869184LL,        8589934592LL,
    4294967296LL,         2147483648LL,         1073741824LL,         536870912LL,
};
#define REF_KINV_Q60 700114967507363239LL
#define REF_PI_Q60 3622009729038561421LL
#define REF_PIO2_Q60 1811004864519280711LL
#define REF_PIO4_Q60 905502432259640355LL

static int64_t ref_rshift_round64(int64_t v, unsigned s)
{
    if (s == 0u)
        return v;
    if (v == INT64_MIN)
        v = INT64_MIN + 1;
    int64_t m = v < 0 ? -v : v;
    int64_t r = (m >> s) + ((m >> (s - 1u)) & 1);
    return v < 0 ? -r : r;
}

static int32_t ref_sat_i32(int64_t v, bool *sat)
{
    if (v > INT32_MAX) { *sat = true; return INT32_MAX; }
    if (v < INT32_MIN) { *sat = true; return INT32_MIN; }
    return (int32_t)v;
}

static int32_t ref_q60_to_q29(int64_t v)
{
    bool s = false;
    return ref_sat_i32(ref_rshift_round64(v, 31u), &s);
}

static void ref_sincos(int32_t x_rad, int32_t *s_out, int32_t *c_out)
{
    int64_t z = (int64_t)x_rad * ((int64_t)1 << 31);
    int quadrant = 0;
    for (int i = 0; i < 3 && z > REF_PIO4_Q60; i++) {
        z -= REF_PIO2_Q60;
        quadrant++;
    }
    for (int i = 0; i < 3 && z < -REF_PIO4_Q60; i++) {
        z += REF_PIO2_Q60;
        quadrant--;
    }
    int64_t x = REF_KINV_Q60, y = 0;
    for (int i = 0; i < 32; i++) {
        int64_t xs = x >> i, ys = y >> i;
        if (z >= 0) {
            x -= ys;
            y += xs;
            z -= ref_atan_q60[i];
        } else {
            x += ys;
            y -= xs;
            z += ref_atan_q60[i];
        }
    }
    int64_t s, c;
    switch ((quadrant + 4) & 3) {
    case 0: s = y;  c = x;  break;
    case 1: s = x;  c = -y; break;
    case 2: s = -y; c = -x; break;
    default: s = -x; c = y; break;
    }
    *s_out = ref_q60_to_q29(s);
    *c_out = ref_q60_to_q29(c);
}

static int32_t ref_atan2_i64(int64_t y, int64_t x)
{
    const int64_t lim = (int64_t)1 << 62;
    if (y > lim) y = lim;
    if (y < -lim) y = -lim;
    if (x > lim) x = lim;
    if (x < -lim) x = -lim;
    if (y == 0)
        return x < 0 ? 1686629713 : 0;
    if (x == 0)
        return y > 0 ? 843314857 : -843314857;
    uint64_t uy = (uint64_t)(y < 0 ? -y : y), ux = (uint64_t)(x < 0 ? -x : x);
    uint64_t m = uy > ux ? uy : ux;
    while (m >= ((uint64_t)1 << 58)) { m >>= 1; uy >>= 1; ux >>= 1; }
    while (m < ((uint64_t)1 << 50)) { m <<= 8; uy <<= 8; ux <<= 8; }
    while (m < ((uint64_t)1 << 57)) { m <<= 1; uy <<= 1; ux <<= 1; }
    int64_t xv = (int64_t)ux, yv = (int64_t)uy, z = 0;
    for (int i = 0; i < 32; i++) {
        int64_t xs = xv >> i, ys = yv >> i;
        if (yv > 0) {
            xv += ys;
            yv -= xs;
            z += ref_atan_q60[i];
        } else {
            xv -= ys;
            yv += xs;
            z -= ref_atan_q60[i];
        }
    }
    if (z < 0) z = 0;
    if (z > REF_PIO2_Q60) z = REF_PIO2_Q60;
    int64_t a = z;
    if (x < 0)
        a = REF_PI_Q60 - a;
    int32_t r = ref_q60_to_q29(a);
    return y < 0 ? -r : r;
}

/* The previous div_q: returns 0 ok, 1 saturated, 2 division by zero. */
static int ref_div_q(int32_t num, int32_t den, unsigned frac, int32_t *quot)
{
    int64_t n = num < 0 ? -(int64_t)num : (int64_t)num;
    int64_t d = den < 0 ? -(int64_t)den : (int64_t)den;
    if (d == 0) {
        *quot = num > 0 ? INT32_MAX : num < 0 ? INT32_MIN : 0;
        return 2;
    }
    bool neg = (num < 0) != (den < 0);
    int64_t q = ((n << frac) + d / 2) / d;
    if (neg)
        q = -q;
    bool sat = false;
    *quot = ref_sat_i32(q, &sat);
    return sat ? 1 : 0;
}

#endif
