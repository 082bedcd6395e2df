/* ms_fixed.c - saturating fixed-point arithmetic and CORDIC trigonometry.
 *
 * Integer only (the float-free build check compiles this file with
 * -mgeneral-regs-only -ffreestanding).  64-bit intermediates everywhere, so a
 * 32-bit ECU pays for 64-bit shifts and adds but never for a float library.
 */
#include "ms_fixed.h"

/* Right shifts of negative values are implementation-defined in C; every
 * compiler this project targets (gcc, clang, arm-none-eabi-gcc) shifts
 * arithmetically.  Refuse to build where that is not so. */
// cppcheck-suppress shiftNegativeLHS ; a right shift, implementation-defined (checked here), not UB
_Static_assert(((int64_t)-5 >> 1) == -3, "arithmetic right shift of signed values required");
// cppcheck-suppress shiftNegativeLHS
_Static_assert((-5 >> 1) == -3, "arithmetic right shift of signed values required");

static inline void set_sat(bool *sat)
{
    if (sat)
        *sat = true;
}

int32_t ms_sat_i32(int64_t v, bool *sat)
{
    if (v > INT32_MAX) {
        set_sat(sat);
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        set_sat(sat);
        return INT32_MIN;
    }
    return (int32_t)v;
}

int32_t ms_add_sat(int32_t a, int32_t b, bool *sat) { return ms_sat_i32((int64_t)a + b, sat); }
int32_t ms_sub_sat(int32_t a, int32_t b, bool *sat) { return ms_sat_i32((int64_t)a - b, sat); }
int32_t ms_neg_sat(int32_t a, bool *sat) { return ms_sat_i32(-(int64_t)a, sat); }
int32_t ms_abs_sat(int32_t a, bool *sat) { return ms_sat_i32(a < 0 ? -(int64_t)a : (int64_t)a, sat); }


ms_q29_t ms_q29_mul_sat(ms_q29_t a, ms_q29_t b, bool *sat)
{
    return ms_sat_i32(ms_rshift_round64((int64_t)a * b, 29u), sat);
}

ms_q16_t ms_q16_mul_sat(ms_q16_t a, ms_q16_t b, bool *sat)
{
    return ms_sat_i32(ms_rshift_round64((int64_t)a * b, 16u), sat);
}

ms_q16_t ms_q16_mul_q29_sat(ms_q16_t a, ms_q29_t b, bool *sat)
{
    return ms_sat_i32(ms_rshift_round64((int64_t)a * b, 29u), sat);
}

/* Leading zeros of a non-zero value (the caller guarantees v != 0). */
static inline unsigned clz32(uint32_t v) { return (unsigned)__builtin_clz(v); }
static inline unsigned clz64(uint64_t v) { return (unsigned)__builtin_clzll(v); }

/* floor((u1 * 2^32 + u0) / v) for u1 < v (the quotient fits 32 bits): long
 * division in two 16-bit digits with 32-bit hardware divides (Hacker's
 * Delight, divlu).  Exact; on a Cortex-M3/M4 about 40 instructions instead
 * of libgcc's generic 64-bit division. */
static uint32_t udiv64_32(uint32_t u1, uint32_t u0, uint32_t v)
{
    const uint32_t b = 65536u;
    const unsigned s = clz32(v);   /* normalise: the divisor's top bit set */
    v <<= s;
    const uint32_t vn1 = v >> 16, vn0 = v & 0xFFFFu;
    const uint32_t un32 = s == 0u ? u1 : (u1 << s) | (u0 >> (32u - s));
    const uint32_t un10 = u0 << s;
    const uint32_t un1 = un10 >> 16, un0 = un10 & 0xFFFFu;
    /* Each digit estimate is at most 2 too large (Knuth, algorithm D). */
    uint32_t q1 = un32 / vn1, rhat = un32 - q1 * vn1;
    for (int k = 0; k < 2 && (q1 >= b || q1 * vn0 > b * rhat + un1); ++k) {
        q1--;
        rhat += vn1;
        if (rhat >= b)
            break;
    }
    const uint32_t un21 = un32 * b + un1 - q1 * v;   /* mod 2^32: the true value is < v */
    uint32_t q0 = un21 / vn1;
    rhat = un21 - q0 * vn1;
    for (int k = 0; k < 2 && (q0 >= b || q0 * vn0 > b * rhat + un0); ++k) {
        q0--;
        rhat += vn1;
        if (rhat >= b)
            break;
    }
    return q1 * b + q0;
}

/* round(num * 2^frac / den), ties away from zero, saturated to int32. */
static ms_fx_status div_q(int32_t num, int32_t den, unsigned frac, int32_t *quot)
{
    /* Magnitudes fit comfortably: |num| * 2^29 + |den| / 2 < 2^61. */
    const uint64_t n = num < 0 ? (uint64_t)0 - (uint64_t)num : (uint64_t)num;
    const uint64_t d = den < 0 ? (uint64_t)0 - (uint64_t)den : (uint64_t)den;
    if (d == 0u) {
        *quot = num > 0 ? INT32_MAX : num < 0 ? INT32_MIN : 0;
        return MS_FX_DIV_ZERO;
    }
    const bool neg = (num < 0) != (den < 0);
    const uint64_t u = (n << frac) + d / 2u;
    /* A quotient of 2^32 or more saturates whatever its value: no division. */
    if ((u >> 32) >= d) {
        *quot = neg ? INT32_MIN : INT32_MAX;
        return MS_FX_SATURATED;
    }
    const int64_t q = (int64_t)udiv64_32((uint32_t)(u >> 32), (uint32_t)u, (uint32_t)d);
    bool sat = false;
    *quot = ms_sat_i32(neg ? -q : q, &sat);
    return sat ? MS_FX_SATURATED : MS_FX_OK;
}

ms_fx_status ms_q29_div(ms_q29_t num, ms_q29_t den, ms_q29_t *quot) { return div_q(num, den, 29u, quot); }
ms_fx_status ms_q16_div(ms_q16_t num, ms_q16_t den, ms_q16_t *quot) { return div_q(num, den, 16u, quot); }

/* ---- conversions ------------------------------------------------------ */

ms_q29_t ms_q29_from_mdeg(int32_t mdeg, bool *sat)
{
    /* 229183 mdeg = 4 rad: beyond, the Q2.29 range ends. */
    if (mdeg > 229183) {
        set_sat(sat);
        return MS_Q29_MAX;
    }
    if (mdeg < -229183) {
        set_sat(sat);
        return MS_Q29_MIN;
    }
    /* Same expression as MS_Q29_MDEG, so tables and code agree bit for bit;
     * 229183 * 2^41 < 2^59, no overflow.  4 rad is 229183.1 mdeg, so the edge
     * values can still round to 2^31: clamp. */
    int64_t m = mdeg < 0 ? -(int64_t)mdeg : (int64_t)mdeg;
    int64_t q = (m * MS_PI_Q39_ + 92160000) / 184320000;
    return ms_sat_i32(mdeg < 0 ? -q : q, sat);
}

/* round(rad * 180 * scale / pi), the inverse of MS_Q29_MDEG's expression:
 * deg*1000 = rad_q29 * 184320000 / (pi * 2^39).  |rad_q29| * 184320000 < 2^59;
 * the extra factor (1 or 1000) is applied to quotient and remainder apart so
 * nothing overflows. */
static int32_t q29_to_scaled_mdeg(ms_q29_t rad, int64_t extra)
{
    int64_t a = rad < 0 ? -(int64_t)rad : (int64_t)rad;
    int64_t n = a * 184320000;
    int64_t q = n / MS_PI_Q39_, r = n % MS_PI_Q39_;      /* r < 2^41 */
    int64_t v = q * extra + (r * extra + MS_PI_Q39_ / 2) / MS_PI_Q39_;
    return (int32_t)(rad < 0 ? -v : v);
}

int32_t ms_q29_to_mdeg(ms_q29_t rad) { return q29_to_scaled_mdeg(rad, 1); }
int32_t ms_q29_to_udeg(ms_q29_t rad) { return q29_to_scaled_mdeg(rad, 1000); }

ms_q16_t ms_q16_from_milli(int32_t milli, bool *sat)
{
    int64_t m = milli < 0 ? -(int64_t)milli : (int64_t)milli;
    int64_t q = (m * 65536 + 500) / 1000;
    return ms_sat_i32(milli < 0 ? -q : q, sat);
}

int32_t ms_q16_to_milli(ms_q16_t x)
{
    int64_t m = x < 0 ? -(int64_t)x : (int64_t)x;
    int64_t q = (m * 1000 + 32768) >> 16;
    return (int32_t)(x < 0 ? -q : q);
}

ms_q16_t ms_q29_to_q16(ms_q29_t x) { return (ms_q16_t)ms_rshift_round64(x, 13u); }

ms_q29_t ms_q16_to_q29(ms_q16_t x, bool *sat) { return ms_sat_i32((int64_t)x * 8192, sat); }

/* ---- CORDIC ------------------------------------------------------------ */

/* Angles inside CORDIC are Q60 (rad * 2^60); vectors Q60 too in rotation
 * mode, normalised to [2^57, 2^58) in vectoring mode.  32 iterations leave a
 * residual angle below atan(2^-31) = 0.25 Q2.29 LSB. */
#define CORDIC_N 32
static const int64_t cordic_atan_q60[CORDIC_N] = { /* round(atan(2^-i) * 2^60) */
    905502432259640355LL, 534549298976576474LL, 282441168888798124LL, 143371547418228444LL,
    71963988336308046LL,  36017075762092179LL,  18012932708689205LL,  9007016009513623LL,
    4503576721087964LL,   2251796950380271LL,   1125899548928887LL,   562949908682076LL,
    281474971118251LL,    140737487656277LL,    70368744090283LL,     35184372077909LL,
    17592186043051LL,     8796093022037LL,      4398046511083LL,      2199023255549LL,
    1099511627776LL,      549755813888LL,       274877906944LL,       137438953472LL,
    68719476736LL,        34359738368LL,        17179869184LL,        8589934592LL,
    4294967296LL,         2147483648LL,         1073741824LL,         536870912LL,
};
static const int64_t CORDIC_KINV_Q60 = 700114967507363239LL; /* prod 1/sqrt(1+2^-2i), i<32 */
static const int64_t PI_Q60 = 3622009729038561421LL;         /* round(pi * 2^60) */
static const int64_t PIO2_Q60 = 1811004864519280711LL;       /* round(pi/2 * 2^60) */
static const int64_t PIO4_Q60 = 905502432259640355LL;        /* round(pi/4 * 2^60) */

/* sin, cos of x (Q2.29 rad) as Q60. */
static void sincos_q60(ms_q29_t x_rad, int64_t *s60, int64_t *c60)
{
    int64_t z = (int64_t)x_rad * ((int64_t)1 << 31);  /* Q60, |z| < 2^62 */
    int quadrant = 0;
    /* |x| < 4 rad, so at most 3 quarter turns to remove (bounded loops). */
    for (int i = 0; i < 3 && z > PIO4_Q60; i++) {
        z -= PIO2_Q60;
        quadrant++;
    }
    for (int i = 0; i < 3 && z < -PIO4_Q60; i++) {
        z += PIO2_Q60;
        quadrant--;
    }
    int64_t x = CORDIC_KINV_Q60, y = 0;
    /* Unrolled: every shift by a constant (three instructions for a 64-bit
     * shift on a 32-bit core instead of a variable-shift sequence). */
#pragma GCC unroll 32
    for (int i = 0; i < CORDIC_N; i++) {
        int64_t xs = x >> i, ys = y >> i;
        if (z >= 0) {
            x -= ys;
            y += xs;
            z -= cordic_atan_q60[i];
        } else {
            x += ys;
            y -= xs;
            z += cordic_atan_q60[i];
        }
    }
    switch ((quadrant + 4) & 3) {
    case 0: *s60 = y;  *c60 = x;  break;
    case 1: *s60 = x;  *c60 = -y; break;
    case 2: *s60 = -y; *c60 = -x; break;
    default: *s60 = -x; *c60 = y; break;
    }
}

static ms_q29_t q60_to_q29(int64_t v)
{
    /* |v| <= ~2^60 (sin/cos) or ~4*2^60 (angles up to pi): result fits. */
    return ms_sat_i32(ms_rshift_round64(v, 31u), 0);
}

void ms_fx_sincos(ms_q29_t x_rad, ms_q29_t *sin_out, ms_q29_t *cos_out)
{
    int64_t s, c;
    sincos_q60(x_rad, &s, &c);
    if (sin_out)
        *sin_out = q60_to_q29(s);
    if (cos_out)
        *cos_out = q60_to_q29(c);
}

ms_q29_t ms_fx_sin(ms_q29_t x_rad)
{
    ms_q29_t s;
    ms_fx_sincos(x_rad, &s, 0);
    return s;
}

ms_q29_t ms_fx_cos(ms_q29_t x_rad)
{
    ms_q29_t c;
    ms_fx_sincos(x_rad, 0, &c);
    return c;
}

ms_fx_status ms_fx_tan(ms_q29_t x_rad, ms_q29_t *tan_out)
{
    int64_t s, c;
    sincos_q60(x_rad, &s, &c);
    /* tan = s / c: Q60 / Q31 = Q29.  |c| >> 29 keeps 31 significant bits. */
    int64_t c31 = ms_rshift_round64(c, 29u);
    bool neg = (s < 0) != (c31 < 0);
    int64_t sm = s < 0 ? -s : s, cm = c31 < 0 ? -c31 : c31;
    if (cm == 0) {
        *tan_out = (s >= 0) == (c >= 0) ? MS_Q29_MAX : MS_Q29_MIN;
        return MS_FX_SATURATED;
    }
    /* |tan| >= 4 exactly when sm >= 4 * cm * 2^29: compare before dividing. */
    if (sm / cm >= ((int64_t)4 << 29)) {
        *tan_out = neg ? MS_Q29_MIN : MS_Q29_MAX;
        return MS_FX_SATURATED;
    }
    int64_t q = (sm + cm / 2) / cm;
    bool sat = false;
    *tan_out = ms_sat_i32(neg ? -q : q, &sat);
    return sat ? MS_FX_SATURATED : MS_FX_OK;
}

/* atan2 of non-negative x, y (not both 0), each < 2^63, as Q60 in [0, pi/2]. */
static int64_t atan2_first_quadrant_q60(uint64_t uy, uint64_t ux)
{
    /* Normalise the larger component into [2^57, 2^58) (6 leading zeros):
     * the CORDIC gain (1.647) and the sqrt(2) of the first iteration then stay
     * below 2^60.  One shift of both components; the larger one sets it. */
    const unsigned lz = clz64(uy > ux ? uy : ux);
    if (lz < 6u) {
        uy >>= 6u - lz;
        ux >>= 6u - lz;
    } else {
        uy <<= lz - 6u;
        ux <<= lz - 6u;
    }
    int64_t x = (int64_t)ux, y = (int64_t)uy, z = 0;
#pragma GCC unroll 32
    for (int i = 0; i < CORDIC_N; i++) {
        int64_t xs = x >> i, ys = y >> i;
        if (y > 0) {
            x += ys;
            y -= xs;
            z += cordic_atan_q60[i];
        } else {
            x -= ys;
            y += xs;
            z -= cordic_atan_q60[i];
        }
    }
    if (z < 0)
        z = 0;
    if (z > PIO2_Q60)
        z = PIO2_Q60;
    return z;
}

ms_q29_t ms_fx_atan2_i64(int64_t y, int64_t x)
{
    const int64_t lim = (int64_t)1 << 62;
    if (y > lim) y = lim;
    if (y < -lim) y = -lim;
    if (x > lim) x = lim;
    if (x < -lim) x = -lim;
    if (y == 0)
        return x < 0 ? MS_Q29_PI : 0;
    if (x == 0)
        return y > 0 ? MS_Q29_PI_2 : -MS_Q29_PI_2;
    uint64_t uy = (uint64_t)(y < 0 ? -y : y), ux = (uint64_t)(x < 0 ? -x : x);
    int64_t a = atan2_first_quadrant_q60(uy, ux);
    if (x < 0)
        a = PI_Q60 - a;
    /* Negate after rounding: atan2(-y, x) == -atan2(y, x) exactly. */
    ms_q29_t r = q60_to_q29(a);
    return y < 0 ? -r : r;
}

ms_q29_t ms_fx_atan2(int32_t y, int32_t x) { return ms_fx_atan2_i64(y, x); }

ms_q29_t ms_fx_atan(ms_q29_t t) { return ms_fx_atan2_i64(t, MS_Q29_ONE); }

ms_q29_t ms_fx_atan_q16(ms_q16_t t) { return ms_fx_atan2_i64(t, MS_Q16_ONE); }
