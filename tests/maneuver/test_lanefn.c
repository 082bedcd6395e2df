/* test_lanefn.c - METHOD.md eq. 5.1: zero far away, peaks where its parameters say, checks. */
#include "ms_lanefn.h"
#include "ms_test.h"

static const ms_lane_params thesis_like = { 3.6, 3.25, 4.1, 3.8, 3.6, 5.3, 4.1, 6.0 };

/* Far before and after the maneuver d(t) vanishes: every term a(1 + cos(pi tanh(t-b))) does. */
static void test_zero_far_away(void)
{
    const ms_lane_params *p = &thesis_like;
    MS_CHECK(fabs(ms_lanefn_double_deg(p, 0.0)) < 2e-3);   /* the run's start: < 0.002 deg */
    MS_CHECK(fabs(ms_lanefn_double_deg(p, -20.0)) < 1e-9);
    MS_CHECK(fabs(ms_lanefn_double_deg(p, 20.0)) < 1e-6);  /* the run's end */
    MS_CHECK(fabs(ms_lanefn_single_deg(p, 0.0)) < 2e-3);
    MS_CHECK(fabs(ms_lanefn_single_deg(p, 20.0)) < 1e-6);
    /* and it is not zero during the maneuver (the test above would pass for d = 0) */
    MS_CHECK(fabs(ms_lanefn_double_deg(p, 3.25)) > 1.0);
}

/* One bump alone (c1 = 0): the maximum is exactly at b1 and equals 2 a1. */
static void test_single_bump_peak(void)
{
    ms_lane_params p = { 3.7, 4.5, 0.0, 4.5, 0, 0, 0, 0 };
    double best = -1.0, t_best = -1.0;
    for (int i = 0; i <= 20000; i++) {
        double t = 0.001 * i, d = ms_lanefn_single_deg(&p, t);
        if (d > best) {
            best = d;
            t_best = t;
        }
    }
    MS_CHECK_NEAR(t_best, 4.5, 1e-9);
    MS_CHECK_NEAR(best, 7.4, 1e-9);
}

/* Four well-separated bumps: extrema at b1 (+2 a1), d1 (-2 c1), b2 (-2 a2), d2 (+2 c2). */
static void test_double_separated_peaks(void)
{
    ms_lane_params p = { 3.0, 3.0, 4.0, 9.0, 2.5, 15.0, 3.5, 21.0 };
    const double where[4] = { 3.0, 9.0, 15.0, 21.0 }, height[4] = { 6.0, -8.0, -5.0, 7.0 };
    for (int k = 0; k < 4; k++) {
        double ext = 0.0, t_ext = 0.0;
        for (int i = -2000; i <= 2000; i++) {  /* +-2 s around the expected time */
            double t = where[k] + 0.001 * i, d = ms_lanefn_double_deg(&p, t);
            if (fabs(d) > fabs(ext)) {
                ext = d;
                t_ext = t;
            }
        }
        MS_CHECK_NEAR(t_ext, where[k], 0.002);     /* neighbours' tails shift it by < 2 ms */
        MS_CHECK_NEAR(ext, height[k], 0.01);
    }
}

/* eq. 5.1 is the sum of bumps a(1 + cos(pi tanh(t - b))) with signs +a1 -c1 -a2 +c2. */
static void test_matches_bump_form(void)
{
    const ms_lane_params *p = &thesis_like;
    for (int i = 0; i <= 100; i++) {
        double t = 0.1 * i;
#define BUMP(a, b) ((a) * (1.0 + cos(3.14159265358979323846 * tanh(t - (b)))))
        double ref1 = BUMP(p->a1, p->b1) - BUMP(p->c1, p->d1);
        double ref = ref1 - BUMP(p->a2, p->b2) + BUMP(p->c2, p->d2);
#undef BUMP
        MS_CHECK_NEAR(ms_lanefn_single_deg(p, t), ref1, 1e-12);
        MS_CHECK_NEAR(ms_lanefn_double_deg(p, t), ref, 1e-12);
    }
}

static void test_validation(void)
{
    ms_lane_check why;
    MS_CHECK(ms_lane_params_validate(&thesis_like, false, &why));
    MS_CHECK_EQ_INT(why.param, -1);
    MS_CHECK(ms_lane_params_in_gene_range(&thesis_like, &why));

    ms_lane_params p = thesis_like;
    p.c1 = -1.0;
    MS_CHECK(!ms_lane_params_validate(&p, false, &why));
    MS_CHECK_EQ_INT(why.param, 2);
    MS_CHECK(strstr(why.rule, "[0, 20]") != NULL);

    p = thesis_like;
    p.d2 = NAN;
    MS_CHECK(!ms_lane_params_validate(&p, false, &why));
    MS_CHECK_EQ_INT(why.param, 7);
    MS_CHECK(ms_lane_params_validate(&p, true, &why));   /* the single lane change ignores the 2nd half */

    p = thesis_like;
    p.d1 = 3.0;   /* before b1 */
    MS_CHECK(!ms_lane_params_validate(&p, false, &why));
    MS_CHECK_EQ_INT(why.param, 3);

    p = thesis_like;
    p.b2 = 3.5;   /* before d1 */
    MS_CHECK(!ms_lane_params_validate(&p, false, &why));
    MS_CHECK_EQ_INT(why.param, 5);

    p = thesis_like;
    p.b1 = 70.0;
    MS_CHECK(!ms_lane_params_validate(&p, false, &why));
    MS_CHECK_EQ_INT(why.param, 1);

    /* valid for a run but outside the thesis's gene construction */
    p = thesis_like;
    p.a1 = 5.0;
    MS_CHECK(ms_lane_params_validate(&p, false, &why));
    MS_CHECK(!ms_lane_params_in_gene_range(&p, &why));
    MS_CHECK_EQ_INT(why.param, 0);
    p = thesis_like;
    p.d2 = p.b2 + 1.2;
    MS_CHECK(!ms_lane_params_in_gene_range(&p, &why));
    MS_CHECK_EQ_INT(why.param, 7);
}

static void test_array_round_trip(void)
{
    double a[MS_LANE_N_PARAMS];
    ms_lane_params q;
    ms_lane_params_to_array(&thesis_like, a);
    MS_CHECK_NEAR(a[5], 5.3, 0);
    ms_lane_params_from_array(&q, a);
    MS_CHECK(memcmp(&q, &thesis_like, sizeof q) == 0);
    MS_CHECK(strcmp(ms_lane_param_name(6), "c2") == 0);
}

int main(void)
{
    MS_RUN(test_zero_far_away);
    MS_RUN(test_single_bump_peak);
    MS_RUN(test_double_separated_peaks);
    MS_RUN(test_matches_bump_form);
    MS_RUN(test_validation);
    MS_RUN(test_array_round_trip);
    return ms_test_finish();
}
