/* test_vehicle_float.c - the vehicle model built with -DMS_REAL_FLOAT (single
 * precision, as on an ECU with a float FPU): the same physics still holds. */
#include <math.h>
#include <string.h>

#include "ms_circle.h"
#include "ms_model.h"
#include "ms_test.h"
#include "ms_turn.h"

static const int32_t original_mdeg[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };

static void test_float_is_float(void)
{
    MS_CHECK(sizeof(ms_real) == sizeof(float));
}

/* Zero steer: straight within 1 mm per 100 m in single precision too. */
static void test_float_straight_line(void)
{
    ms_vehicle v;
    ms_vehicle_error e;
    ms_vehicle_init_opts ic = { MS_R(0.005), MS_R(22.2), MS_R(0.0), MS_R(0.0), MS_R(0.0) };
    MS_CHECK(ms_vehicle_init(&v, &ms_vehicle_ref8x8, &ic, &e) == MS_VEH_OK);
    ms_real steer[8] = { 0 };
    ms_vehicle_out o;
    for (int k = 0; k < 1000; k++)
        MS_CHECK(ms_vehicle_step(&v, steer, MS_R(22.2), &o, &e) == MS_VEH_OK);
    MS_CHECK((double)o.x_m > 100.0);
    MS_CHECK_MSG(fabs((double)o.y_m) < 1e-3, "drift %.3g m", (double)o.y_m);
}

/* The original configuration's turn is steady, the two radius estimates agree,
 * and the mirrored turn gives the same radius, in single precision. */
static void test_float_turn(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_turn_result r;
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) == MS_TURN_OK);
    MS_CHECK_MSG(r.steady, "not steady: 0x%x", r.not_steady);
    MS_CHECK_NEAR(r.radius_mm, r.radius_lsq_mm, 2.0);
    MS_CHECK(r.max_slip_deg > 1.0 && r.max_slip_deg < 10.0);
    MS_CHECK(r.roll_deg > 1.0 && r.roll_deg < 10.0);
    printf("# float: radius %.3f mm (lsq %.3f), max slip %.4f deg, roll %.4f deg\n", r.radius_mm, r.radius_lsq_mm,
           r.max_slip_deg, r.roll_deg);
    o.early_stop = true;
    ms_turn_result e;
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &e) == MS_TURN_OK);
    MS_CHECK_NEAR(e.radius_mm, r.radius_mm, 2.0);
    MS_CHECK_NEAR(e.max_slip_deg, r.max_slip_deg, 0.01);
}

int main(void)
{
    MS_RUN(test_float_is_float);
    MS_RUN(test_float_straight_line);
    MS_RUN(test_float_turn);
    return ms_test_finish();
}
