/* test_kingpin.c - wheel-angle kinematics about an inclined, offset kingpin
 * (core/model/ms_kingpin.h) against hand-computed small-angle results and signs. */
#include <math.h>

#include "ms_kingpin.h"
#include "ms_test.h"

#define D2R (3.14159265358979323846 / 180.0)

/* A vertical kingpin through the contact centre is the rigid wheel, bit for bit. */
static void test_vertical_kingpin_is_rigid(void)
{
    ms_kingpin k;
    ms_kingpin_init(&k, 0, 0, 0, 0, true);
    MS_CHECK(!k.tilted && !k.offset);
    const double th[4] = { 0.0, 0.3, -0.45, 1e-9 };
    for (int i = 0; i < 4; i++) {
        ms_kingpin_pose ps;
        ms_kingpin_pose_at(&k, th[i], &ps);
        MS_CHECK(ps.delta_rad == th[i]);
        MS_CHECK(ps.cos_delta == cos(th[i]) && ps.sin_delta == sin(th[i]));
        MS_CHECK(ps.gamma_rad == 0.0 && ps.dx_m == 0.0 && ps.dy_m == 0.0);
    }
}

/* Scrub radius and caster trail alone: the contact centre runs on a circle
 * about the kingpin's ground point; at 90 deg a left wheel's contact centre
 * (outboard by r_s, behind by t) has swung to r_s ahead and t outboard. */
static void test_offsets_move_the_contact_centre(void)
{
    const double rs = 0.1, t = 0.04;
    for (int side = 0; side < 2; side++) {
        ms_kingpin k;
        ms_kingpin_init(&k, 0, 0, rs, t, side == 0);
        double sl = side == 0 ? 1.0 : -1.0;
        MS_CHECK_NEAR(k.d0x, -t, 1e-15);
        MS_CHECK_NEAR(k.d0y, sl * rs, 1e-15);
        for (double th = -0.6; th <= 0.6; th += 0.1) {
            ms_kingpin_pose ps;
            ms_kingpin_pose_at(&k, th, &ps);
            double ex = k.d0x + ps.dx_m, ey = k.d0y + ps.dy_m;
            MS_CHECK_NEAR(hypot(ex, ey), hypot(rs, t), 1e-12);
            MS_CHECK_NEAR(ps.delta_rad, th, 1e-15);
        }
        ms_kingpin_pose ps;
        ms_kingpin_pose_at(&k, 0.5 * 3.14159265358979323846, &ps);
        /* C - K = R(90 deg) (-t, sl rs) = (-sl rs, -t) */
        MS_CHECK_NEAR(k.d0x + ps.dx_m, -sl * rs, 1e-12);
        MS_CHECK_NEAR(k.d0y + ps.dy_m, -t, 1e-12);
    }
    /* steering left, a left wheel with positive scrub moves its contact centre forward */
    ms_kingpin k;
    ms_kingpin_init(&k, 0, 0, rs, 0, true);
    ms_kingpin_pose ps;
    ms_kingpin_pose_at(&k, 0.4, &ps);
    MS_CHECK_NEAR(ps.dx_m, -rs * sin(0.4), 1e-12);   /* (0, rs) rotated by +0.4: x = -rs sin */
    MS_CHECK_NEAR(ps.dy_m, rs * (cos(0.4) - 1.0), 1e-12);
}

/* Caster leans both wheels into the turn by about -sin(tau) sin(theta) (ISO
 * inclination: + = top to the right), kingpin inclination leans both outward
 * by about sin(sigma) (1 - cos theta); the small-angle formulas hold to
 * second order in the axis angles. */
static void test_camber_from_caster_and_inclination(void)
{
    const double tau = 4.0 * D2R, sig = 7.0 * D2R;
    for (int side = 0; side < 2; side++) {
        bool left = side == 0;
        double sl = left ? 1.0 : -1.0;
        ms_kingpin kc, ki;
        ms_kingpin_init(&kc, 0, tau, 0, 0, left);
        ms_kingpin_init(&ki, sig, 0, 0, 0, left);
        for (double th = -0.5; th <= 0.5; th += 0.05) {
            ms_kingpin_pose pc, pi;
            ms_kingpin_pose_at(&kc, th, &pc);
            ms_kingpin_pose_at(&ki, th, &pi);
            MS_CHECK_NEAR(pc.gamma_rad, -sin(tau) * sin(th), 2e-4);
            /* outward: left wheel leans to +y (ISO inclination < 0), right wheel to -y */
            MS_CHECK_NEAR(-sl * pi.gamma_rad, sin(sig) * (1.0 - cos(th)), 2e-4);
            if (fabs(th) > 0.1) {
                MS_CHECK(pc.gamma_rad * th < 0.0);        /* steered left (th > 0): top leans left */
                MS_CHECK(-sl * pi.gamma_rad > 0.0);       /* positive camber at either lock */
            }
        }
    }
}

/* About an inclined axis the wheel's heading is not the actuator's angle:
 * exactly at 0, odd in theta for one wheel, the mirror image for the other,
 * and close to theta (within (1 - kz) of it) at the axis angles of trucks. */
static void test_heading_about_an_inclined_axis(void)
{
    ms_kingpin kl, kr;
    ms_kingpin_init(&kl, 7.0 * D2R, 4.0 * D2R, 0.1, 0.04, true);
    ms_kingpin_init(&kr, 7.0 * D2R, 4.0 * D2R, 0.1, 0.04, false);
    ms_kingpin_pose p0;
    ms_kingpin_pose_at(&kl, 0.0, &p0);
    MS_CHECK(p0.delta_rad == 0.0 && p0.gamma_rad == 0.0);
    MS_CHECK(fabs(p0.dx_m) < 1e-15 && fabs(p0.dy_m) < 1e-15);
    for (double th = 0.05; th <= 0.55; th += 0.05) {
        ms_kingpin_pose a, b, m;
        ms_kingpin_pose_at(&kl, th, &a);
        ms_kingpin_pose_at(&kr, -th, &m);           /* the mirror image of a */
        MS_CHECK_NEAR(m.delta_rad, -a.delta_rad, 1e-14);
        MS_CHECK_NEAR(m.gamma_rad, -a.gamma_rad, 1e-14);
        MS_CHECK_NEAR(m.dx_m, a.dx_m, 1e-14);
        MS_CHECK_NEAR(m.dy_m, -a.dy_m, 1e-14);
        ms_kingpin_pose_at(&kl, -th, &b);
        MS_CHECK(a.delta_rad > 0.0 && b.delta_rad < 0.0);
        MS_CHECK_NEAR(a.delta_rad, th, th * (1.0 - kl.kz) * 2.0 + 1e-4);
        MS_CHECK_NEAR(hypot(a.cos_delta, a.sin_delta), 1.0, 1e-14);
    }
}

/* The moment about the kingpin: a lateral force one caster trail behind the
 * axis aligns the wheel (-t Fy); the vertical load lifted by the inclination
 * centres it (about -Fz r_s sin(sigma) sin(theta) beyond the static load's);
 * the tire's aligning moment counts by cos of the axis tilt. */
static void test_kingpin_moment(void)
{
    const double t = 0.05, rs = 0.1, sig = 8.0 * D2R;
    ms_kingpin k;
    ms_kingpin_pose ps;
    ms_kingpin_init(&k, 0, 0, 0, t, true);
    ms_kingpin_pose_at(&k, 0.0, &ps);
    MS_CHECK_NEAR(ms_kingpin_moment(&k, &ps, 0, 5000.0, 0, 30000.0, 30000.0), -t * 5000.0, 1e-9);
    MS_CHECK_NEAR(ms_kingpin_moment(&k, &ps, 0, 0, 300.0, 30000.0, 30000.0), 300.0, 1e-12);
    ms_kingpin_init(&k, 0, 0, rs, 0, true);
    ms_kingpin_pose_at(&k, 0.3, &ps);
    /* a drive force outboard of the axis turns a left wheel to the right */
    MS_CHECK_NEAR(ms_kingpin_moment(&k, &ps, 1000.0, 0, 0, 30000.0, 30000.0), -rs * 1000.0, 1e-9);
    ms_kingpin_init(&k, sig, 0, rs, 0, true);
    for (double th = -0.5; th <= 0.5; th += 0.1) {
        ms_kingpin_pose_at(&k, th, &ps);
        double m = ms_kingpin_moment(&k, &ps, 0, 0, 0, 30000.0, 30000.0);
        MS_CHECK_NEAR(m, -30000.0 * rs * sin(sig) * sin(th), 0.02 * 30000.0 * rs * sin(sig) * fabs(sin(th)) + 1e-9);
        if (fabs(th) > 0.05)
            MS_CHECK(m * th < 0.0);                 /* self-centring either way */
    }
    ms_kingpin_pose_at(&k, 0.0, &ps);
    MS_CHECK_NEAR(ms_kingpin_moment(&k, &ps, 0, 0, 0, 30000.0, 30000.0), 0.0, 1e-9);  /* set at rest */
    ms_kingpin_init(&k, sig, 5.0 * D2R, 0, 0, true);
    ms_kingpin_pose_at(&k, 0.0, &ps);
    MS_CHECK_NEAR(ms_kingpin_moment(&k, &ps, 0, 0, 300.0, 30000.0, 30000.0), 300.0 * k.kz, 1e-12);
}

int main(void)
{
    MS_RUN(test_vertical_kingpin_is_rigid);
    MS_RUN(test_offsets_move_the_contact_centre);
    MS_RUN(test_camber_from_caster_and_inclination);
    MS_RUN(test_heading_about_an_inclined_axis);
    MS_RUN(test_kingpin_moment);
    return ms_test_finish();
}
