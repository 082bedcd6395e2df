/* steerplant_report.c - see steerplant_report.h. */
#include "steerplant_report.h"

const int32_t plant_original_mdeg[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };

ms_cfg_error plant_steer_cfg(const ms_vehicle_params *vp, const int32_t *thesis_mdeg,
                             ms_steer_cfg *cfg, ms_cfg_result *cres)
{
    return ms_turn_steer_cfg(vp, thesis_mdeg ? thesis_mdeg : plant_original_mdeg, cfg, cres);
}

void plant_default_lane(ms_lane_params *lp, bool single)
{
    (void)single;
    *lp = ms_lane_params_example;
}

void plant_print_turn(FILE *o, const ms_turn_opts *opts, const ms_turn_result *r)
{
    fprintf(o, "speed_kmh=%.3f\n", opts->speed_mps * 3.6);
    fprintf(o, "radius_mm=%.2f\n", r->radius_mm);
    fprintf(o, "radius_lsq_mm=%.2f\n", r->radius_lsq_mm);
    fprintf(o, "radius_cog_mm=%.2f\n", r->radius_cog_mm);
    fprintf(o, "max_slip_deg=%.4f\n", r->max_slip_deg);
    fprintf(o, "max_slip_wheel=%d\n", r->max_slip_wheel);
    fprintf(o, "lat_acc_g=%.4f\n", r->lat_acc_cog_g);
    fprintf(o, "roll_deg=%.4f\n", r->roll_deg);
    fprintf(o, "yaw_rate_dps=%.4f\n", r->yaw_rate_dps);
    fprintf(o, "min_fz_n=%.1f\n", r->min_fz_n);
    fprintf(o, "steady=%d\n", r->steady ? 1 : 0);
    fprintf(o, "simulated_s=%.3f\n", r->simulated_s);
}

void plant_print_dlc(FILE *o, const ms_dlc_opts *opts, const ms_dlc_result *r)
{
    fprintf(o, "speed_kmh=%.3f\n", opts->speed_mps * 3.6);
    fprintf(o, "passed=%d\n", r->passed ? 1 : 0);
    fprintf(o, "cost_mm=%.3f\n", r->cost_mm);
    fprintf(o, "max_steer_pct=%.3f\n", r->max_steer_pct);
    fprintf(o, "max_slip_deg=%.4f\n", r->max_slip_deg);
    fprintf(o, "max_lat_acc_g=%.4f\n", r->max_lat_acc_g);
    fprintf(o, "max_yaw_rate_dps=%.4f\n", r->max_yaw_rate_dps);
    fprintf(o, "max_roll_deg=%.4f\n", r->max_roll_deg);
    fprintf(o, "min_fz_n=%.1f\n", r->min_fz_n);
    fprintf(o, "max_rear_steer_deg=%.4f\n", r->max_rear_steer_deg);
    fprintf(o, "final_y_m=%.4f\n", r->final_y_m);
    fprintf(o, "simulated_s=%.3f\n", r->simulated_s);
}
