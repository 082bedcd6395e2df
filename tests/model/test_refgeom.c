/* The steering configuration shipped as ms_cfg_original and the built-in
 * reference vehicle must describe the same 8x8 (axle positions and tracks to
 * the millimetre): the steering core, the CAN node and the ECU use the first,
 * the simulator the second. */
#include <math.h>

#include "ms_config.h"
#include "ms_test.h"
#include "ms_vehicle.h"

static void test_refgeom_same_vehicle(void)
{
    MS_CHECK_EQ_INT(ms_cfg_original.n_axles, ms_vehicle_ref8x8.n_axles);
    for (unsigned a = 0; a < ms_cfg_original.n_axles; a++) {
        double x_mm = (double)ms_vehicle_ref8x8.axle[a].x_m * 1000.0;
        double w_mm = (double)ms_vehicle_ref8x8.axle[a].track_m * 1000.0;
        MS_CHECK_NEAR(ms_cfg_original.axle[a].x_mm, x_mm, 0.5);
        MS_CHECK_NEAR(ms_cfg_original.axle[a].track_mm, w_mm, 0.5);
    }
}

int main(void)
{
    MS_RUN(test_refgeom_same_vehicle);
    return ms_test_finish();
}
