/* test_tire.c - the PAC2002 aligning moment and camber terms (core/model/ms_tire.h)
 * against the Magic Formula's published shape and hand-computed slopes. */
#include <math.h>
#include <string.h>

#include "ms_test.h"
#include "ms_tire.h"
#include "ms_vehicle.h"

#define D2R (3.14159265358979323846 / 180.0)

/* The reference tire with the data set's [ALIGNING_COEFFICIENTS] as published
 * (the 315/80 R22.5 PAC2002 truck set, docs/model.md). */
static ms_tire_params published_tire(void)
{
    ms_tire_params t = ms_vehicle_ref8x8.tire;
    t.qbz1 = 5.8978; t.qbz2 = -0.1535; t.qbz3 = -2.0052; t.qbz4 = 0.62731; t.qbz5 = -0.92709;
    t.qbz9 = 10.637; t.qbz10 = 0; t.qcz1 = 1.4982;
    t.qdz1 = 0.085549; t.qdz2 = -0.025298; t.qdz3 = 0.21486; t.qdz4 = -3.9098;
    t.qdz6 = -0.0013373; t.qdz7 = 0.0013869; t.qdz8 = -0.053513; t.qdz9 = 0.025817;
    t.qez1 = -0.0084519; t.qez2 = 0.0097389; t.qez3 = 0; t.qez4 = 4.3583; t.qez5 = -645.04;
    t.qhz1 = 0.0085657; t.qhz2 = -0.0042922; t.qhz3 = 0.14763; t.qhz4 = -0.29999;
    t.ssz1 = -0.019408; t.ssz2 = 0.025786; t.ssz3 = 0.31908; t.ssz4 = -0.50765;
    return t;
}

static ms_tire_force eval(const ms_tire_params *t, double fz, double gamma, double kappa, double alpha)
{
    ms_tire_load ld;
    ms_tire_set_load(t, (ms_real)fz, (ms_real)gamma, &ld);
    ms_tire_force f;
    ms_tire_force_eval(t, &ld, (ms_real)kappa, (ms_real)alpha, &f);
    return f;
}

/* Without aligning coefficients (QDZ*, SSZ* = 0) the moment is exactly 0. */
static void test_no_coefficients_no_moment(void)
{
    ms_tire_params t = published_tire();
    t.qdz1 = t.qdz2 = t.qdz3 = t.qdz4 = t.qdz6 = t.qdz7 = t.qdz8 = t.qdz9 = 0;
    t.ssz1 = t.ssz2 = t.ssz3 = t.ssz4 = 0;
    for (double a = -0.3; a <= 0.3; a += 0.05)
        for (double k = -0.2; k <= 0.2; k += 0.1) {
            ms_tire_force f = eval(&t, 30000.0, 0.03, k, a);
            MS_CHECK(f.mz_nm == 0.0);
        }
    ms_tire_force f = eval(&t, 0.0, 0.0, 0.0, 0.05);
    MS_CHECK(f.fx_n == 0.0 && f.fy_n == 0.0 && f.mz_nm == 0.0);
}

/* Pure side slip, upright wheel: the published shape of Mz(alpha) (Pacejka,
 * Tire and Vehicle Dynamics, Fig. 4.13 / 4.26 type curves): through zero
 * near alpha = 0 with the aligning stiffness t(0) * |Ky| (the lateral force
 * one pneumatic trail Dt behind the contact centre), positive (turning the
 * tire towards its velocity) for positive slip, a peak at a few degrees,
 * then falling through zero where the trail does (Ct atan(Bt alpha_t) =
 * pi/2 for the near-zero Et of this set) and negative beyond. */
static void test_aligning_moment_shape(void)
{
    const ms_tire_params t = published_tire();
    const double fz = 35000.0;
    ms_tire_load ld;
    ms_tire_set_load(&t, (ms_real)fz, 0, &ld);
    /* slope at the zero-force slip */
    double h = 1e-5, a0 = -(double)ld.shy;
    double slope = (eval(&t, fz, 0, 0, a0 + h).mz_nm - eval(&t, fz, 0, 0, a0 - h).mz_nm) / (2.0 * h);
    double t0 = (double)ld.dt * cos((double)ld.ct * atan((double)ld.bt * (a0 + (double)ld.sht)));
    double kya = fabs((double)ld.ky);
    MS_CHECK_NEAR(slope, t0 * kya, 0.03 * t0 * kya);
    MS_CHECK(t0 > 0.03 && t0 < 0.08);   /* peak trail QDZ1 R0 = 0.054 m at the nominal load */
    /* peak and zero crossing */
    double best = -1e9, a_best = 0, a_zero = -1;
    double prev = eval(&t, fz, 0, 0, 0.0).mz_nm;
    for (double a = 0.0005; a <= 0.5; a += 0.0005) {
        double m = eval(&t, fz, 0, 0, a).mz_nm;
        if (m > best) {
            best = m;
            a_best = a;
        }
        if (a_zero < 0 && prev > 0 && m <= 0)
            a_zero = a;
        prev = m;
    }
    MS_CHECK_MSG(a_best > 1.0 * D2R && a_best < 8.0 * D2R, "Mz peak at %.2f deg", a_best / D2R);
    MS_CHECK(best > 500.0 && best < 3000.0);
    /* the trail's zero: Ct atan(Bt at) = pi/2 */
    double a_trail0 = tan(0.5 * 3.14159265358979323846 / (double)ld.ct) / (double)ld.bt - (double)ld.sht;
    MS_CHECK_MSG(a_zero > 0 && fabs(a_zero - a_trail0) < 2.0 * D2R, "Mz zero at %.2f deg, trail zero %.2f deg",
                 a_zero / D2R, a_trail0 / D2R);
    MS_CHECK(eval(&t, fz, 0, 0, 0.45).mz_nm < 0.0);
    /* positive slip: the force pushes right (PKY1 < 0), the moment turns the tire left */
    ms_tire_force f = eval(&t, fz, 0, 0, 2.0 * D2R);
    MS_CHECK(f.fy_n < 0.0 && f.mz_nm > 0.0);
    printf("# Mz: slope %.0f N m/rad (t0 %.4f m x Ky %.0f N/rad), peak %.0f N m at %.2f deg, zero at %.2f deg "
           "(trail zero %.2f deg)\n", slope, t0, kya, best, a_best / D2R, a_zero / D2R, a_trail0 / D2R);
}

/* With the offsets that make the tire asymmetric removed, Mz is odd in alpha. */
static void test_aligning_moment_odd(void)
{
    ms_tire_params t = published_tire();
    t.phy1 = t.pvy1 = 0;
    t.qhz1 = t.qhz2 = 0;
    t.qdz6 = t.qdz7 = 0;
    t.ssz1 = t.ssz2 = 0;
    t.pey3 = 0;
    t.qez4 = 0;   /* the trail's curvature depends on the sign of alpha_t by design */
    for (double a = 0.01; a < 0.3; a += 0.02) {
        ms_tire_force p = eval(&t, 28000.0, 0, 0, a), m = eval(&t, 28000.0, 0, 0, -a);
        MS_CHECK_NEAR(m.mz_nm, -p.mz_nm, 1e-9 * fabs(p.mz_nm) + 1e-9);
        MS_CHECK_NEAR(m.fy_n, -p.fy_n, 1e-9 * fabs(p.fy_n) + 1e-9);
    }
}

/* Combined slip: longitudinal slip moves the equivalent trail angle up the
 * curve, so at a small slip angle braking or driving lowers the trail part of
 * the moment; the longitudinal force adds s Fx with the hand-computed arm
 * s = (SSZ1 + SSZ2 Fy / Fz0) R0 (upright wheel). */
static void test_aligning_moment_combined(void)
{
    ms_tire_params t = published_tire();
    const double fz = 30000.0, a = 2.0 * D2R;
    ms_tire_params tn = t;
    tn.ssz1 = tn.ssz2 = tn.ssz3 = tn.ssz4 = 0;
    double m0 = eval(&tn, fz, 0, 0, a).mz_nm;
    double mb = eval(&tn, fz, 0, -0.1, a).mz_nm;
    double md = eval(&tn, fz, 0, 0.1, a).mz_nm;
    MS_CHECK(m0 > 0.0);
    MS_CHECK_MSG(fabs(mb) < 0.6 * m0 && fabs(md) < 0.6 * m0, "trail moment %.0f, braking %.0f, driving %.0f", m0,
                 mb, md);
    for (double k = -0.1; k <= 0.1; k += 0.05) {
        ms_tire_force f = eval(&t, fz, 0, k, a), g = eval(&tn, fz, 0, k, a);
        double arm = ((double)t.ssz1 + (double)t.ssz2 * f.fy_n / (double)t.fnomin_n) * (double)t.unloaded_radius_m;
        MS_CHECK_NEAR(f.mz_nm - g.mz_nm, arm * f.fx_n, 1e-6 * fabs(arm * f.fx_n) + 1e-9);
    }
}

/* Camber: at zero slip the force acts towards the lean (PVY3 < 0 with the ISO
 * inclination, + = top to the right) with the hand-computed camber stiffness
 * dFy/dgamma = Ky PHY3 + Fz (PVY3 + PVY4 dfz); gamma = 0 is the upright tire. */
static void test_camber_thrust(void)
{
    const ms_tire_params t = published_tire();
    const double fz = 30000.0, g = 0.5 * D2R;
    ms_tire_load ld;
    ms_tire_set_load(&t, (ms_real)fz, 0, &ld);
    double a0 = -(double)ld.shy;   /* the upright tire's zero-force slip, near enough for the slope */
    double dfz = (fz - (double)t.fnomin_n) / (double)t.fnomin_n;
    double slope = (eval(&t, fz, g, 0, a0).fy_n - eval(&t, fz, -g, 0, a0).fy_n) / (2.0 * g);
    double hand = (double)ld.ky * (double)t.phy3 + fz * ((double)t.pvy3 + (double)t.pvy4 * dfz);
    MS_CHECK_NEAR(slope, hand, 0.05 * fabs(hand));
    MS_CHECK(slope < 0.0);
    ms_tire_force up = eval(&t, fz, 0, 0.01, 0.02);
    ms_tire_load l0;
    ms_tire_set_load(&t, (ms_real)fz, 0, &l0);
    MS_CHECK(l0.shy == ld.shy && l0.ky == ld.ky);
    MS_CHECK(up.fy_n == eval(&t, fz, 0.0, 0.01, 0.02).fy_n);
    printf("# camber stiffness %.0f N/rad (hand %.0f)\n", slope, hand);
}

int main(void)
{
    MS_RUN(test_no_coefficients_no_moment);
    MS_RUN(test_aligning_moment_shape);
    MS_RUN(test_aligning_moment_odd);
    MS_RUN(test_aligning_moment_combined);
    MS_RUN(test_camber_thrust);
    return ms_test_finish();
}
