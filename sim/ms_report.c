/* ms_report.c - see ms_report.h. */
#include "ms_report.h"

const char *ms_report_wheel_name(int w, char *buf, size_t n)
{
    if (w < 0 || w >= MS_MAX_WHEELS)
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%c%d", (w & 1) ? 'R' : 'L', w / 2 + 1);
    return buf;
}

int ms_report_turn(FILE *o, const char *prog, const ms_turn_opts *opts, const ms_turn_result *r,
                   bool allow_unsteady)
{
    char wl[16];
    fprintf(o, "model=%s\n", ms_model_kind_name(opts->model));
    fprintf(o, "speed_kmh=%.3f\n", opts->speed_mps * 3.6);
    fprintf(o, "dt_s=%g\n", opts->dt_s);
    fprintf(o, "steady=%d\n", r->steady ? 1 : 0);
    fprintf(o, "simulated_s=%.3f\n", r->simulated_s);
    if (!r->steady) {
        fprintf(o, "not_steady=%s%s%s%s%s%s\n", (r->not_steady & MS_TURN_NS_RADIUS_DRIFT) ? "radius_drift," : "",
                (r->not_steady & MS_TURN_NS_SPEED) ? "speed_off_target," : "",
                (r->not_steady & MS_TURN_NS_SLIP_DRIFT) ? "slip_drift," : "",
                (r->not_steady & MS_TURN_NS_LIFTOFF) ? "wheel_lift_off," : "",
                (r->not_steady & MS_TURN_NS_NO_CIRCLE) ? "not_a_circle," : "",
                (r->not_steady & MS_TURN_NS_LOST) ? "lost," : "");
        if (r->lost) {
            /* what happened and when: the state of the last sample */
            fprintf(o, "lost_reason=%s\nlost_at_s=%.3f\nlost_speed_mps=%.3f\nlost_body_slip_deg=%.2f\n"
                       "lost_yaw_rate_dps=%.2f\n",
                    ms_turn_lost_name(r->lost), r->lost_at_s, r->lost_speed_mps, r->lost_body_slip_deg,
                    r->lost_yaw_rate_dps);
            fprintf(stderr, "%s: the turn ended at t = %.3f s: %s (speed %.2f m/s, body slip %.1f deg, yaw rate "
                            "%.1f deg/s); not steady\n",
                    prog, r->lost_at_s,
                    r->lost == MS_TURN_LOST_SPIN_OUT    ? "the vehicle spun out"
                    : r->lost == MS_TURN_LOST_SPEED_LOW ? "its speed fell below the model's range (0.5 m/s)"
                    : r->lost == MS_TURN_LOST_SPEED_HIGH ? "its speed rose above the model's range (45 m/s)"
                                                         : "the model's state stopped being finite",
                    r->lost_speed_mps, r->lost_body_slip_deg, r->lost_yaw_rate_dps);
        }
        fprintf(o, "radius_half1_mm=%.3f\nradius_half2_mm=%.3f\nmax_speed_dev_mps=%.4f\n", r->radius_half1_mm,
                r->radius_half2_mm, r->max_speed_dev_mps);
        if (!allow_unsteady) {
            fprintf(stderr, "%s: the analysis window is not steady: figures withheld "
                            "(--allow-unsteady prints them anyway)\n", prog);
            return 3;
        }
    }
    fprintf(o, "radius_mm=%.3f\n", r->radius_mm);
    fprintf(o, "radius_lsq_mm=%.3f\n", r->radius_lsq_mm);
    fprintf(o, "radius_cog_mm=%.3f\n", r->radius_cog_mm);
    fprintf(o, "max_slip_deg=%.4f\n", r->max_slip_deg);
    fprintf(o, "max_slip_wheel=%s\n", ms_report_wheel_name(r->max_slip_wheel, wl, sizeof wl));
    fprintf(o, "lat_acc_cog_g=%.4f\n", r->lat_acc_cog_g);
    fprintf(o, "lat_acc_body_g=%.4f\n", r->lat_acc_body_g);
    fprintf(o, "roll_deg=%.4f\n", r->roll_deg);
    fprintf(o, "yaw_rate_dps=%.4f\n", r->yaw_rate_dps);
    fprintf(o, "min_fz_n=%.1f\n", r->min_fz_n);
    fprintf(o, "\n%-34s %14s\n", "steady turn", "value");
    fprintf(o, "%-34s %14.1f\n", "curb-to-curb radius, 3-point (mm)", r->radius_mm);
    fprintf(o, "%-34s %14.1f\n", "curb-to-curb radius, LSQ (mm)", r->radius_lsq_mm);
    fprintf(o, "%-34s %14.1f\n", "CoG path radius (mm)", r->radius_cog_mm);
    fprintf(o, "%-34s %14.3f\n", "max |slip| (deg)", r->max_slip_deg);
    fprintf(o, "%-34s %14s\n", "  at wheel", ms_report_wheel_name(r->max_slip_wheel, wl, sizeof wl));
    fprintf(o, "%-34s %14.4f\n", "lat. acc. at CoG (g)", r->lat_acc_cog_g);
    fprintf(o, "%-34s %14.4f\n", "lat. acc. body-fixed (g)", r->lat_acc_body_g);
    fprintf(o, "%-34s %14.3f\n", "roll (deg)", r->roll_deg);
    fprintf(o, "%-34s %14.3f\n", "yaw rate (deg/s)", r->yaw_rate_dps);
    fprintf(o, "%-34s %14.0f\n", "min tire load (N)", r->min_fz_n);
    return r->steady ? 0 : 3;
}

void ms_report_dlc(FILE *o, const ms_dlc_opts *opts, const ms_lane_params *lp, const ms_dlc_result *r)
{
    const ms_course *c = &r->course;
    char wfz[8], wsl[8];
    ms_report_wheel_name(r->min_fz_wheel, wfz, sizeof wfz);
    ms_report_wheel_name(r->max_slip_wheel, wsl, sizeof wsl);
    bool single = opts->single;
    fprintf(o, "maneuver=%s\n", single ? "single_lane_change" : "double_lane_change");
    fprintf(o, "status=%s\n", r->status == MS_DLC_OK ? "ok" : ms_dlc_status_name(r->status));
    fprintf(o, "params=%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", lp->a1, lp->b1, lp->c1, lp->d1, lp->a2,
            lp->b2, lp->c2, lp->d2);
    fprintf(o, "speed_target_kmh=%.3f\n", opts->speed_mps * 3.6);
    fprintf(o, "lane_basis=%s\n", ms_dlc_lane_basis_name(opts->lane_basis));
    fprintf(o, "course_B_m=%.4f\ncourse_span_L_m=%.4f\ncourse_W1_m=%.4f\ncourse_W2_m=%.4f\n", c->b_m, c->span_m,
            c->w1_m, c->w2_m);
    fprintf(o, "course_start_m=%.3f\ncourse_end_m=%.3f\n", c->start_x_m, c->end_x_m);
    if (r->course_entry_t_s >= 0.0)
        fprintf(o, "course_entry_t_s=%.3f\n", r->course_entry_t_s);
    else
        fprintf(o, "course_entry_t_s=-\n");
    fprintf(o, "cost_sample_interval_s=%.3f\n", MS_DLC_COST_DT_S);
    fprintf(o, "cost=%.1f\n", r->cost_mm);
    fprintf(o, "fitness=%.1f\n", r->cost_mm > 0.0 ? -r->cost_mm : 0.0);
    fprintf(o, "passed=%d\n", r->passed ? 1 : 0);
    for (int k = 0; k < MS_COURSE_CORNERS; k++)
        fprintf(o, "cost_%s=%.1f\n", ms_course_corner_name(k), r->cost.corner_cost_mm[k]);
    for (int k = 0; k < c->n_sec; k++)
        fprintf(o, "cost_%s=%.1f\n", ms_course_section_name(k), r->cost.section_cost_mm[k]);
    fprintf(o, "max_violation_mm=%.1f\n", r->cost.max_violation_mm);
    if (r->cost.have_clearance) {
        fprintf(o, "min_clearance_mm=%.1f\nmin_clearance_corner=%s\nmin_clearance_section=%s\n"
                   "min_clearance_t_s=%.2f\n",
                r->cost.min_clearance_mm, ms_course_corner_name(r->cost.min_clearance_corner),
                ms_course_section_name(r->cost.min_clearance_section), r->min_clearance_t_s);
    } else {
        fprintf(o, "min_clearance_mm=-\nmin_clearance_corner=-\nmin_clearance_section=-\nmin_clearance_t_s=-\n");
    }
    fprintf(o, "max_steer_pct=%.2f\n", r->max_steer_pct);
    fprintf(o, "min_speed_kmh=%.3f\nmax_speed_kmh=%.3f\n", r->min_speed_kmh, r->max_speed_kmh);
    fprintf(o, "max_throttle_pct=%.2f\nmax_brake_pct=%.2f\n", r->max_throttle_pct, r->max_brake_pct);
    fprintf(o, "max_lat_acc_g=%.4f\nmax_lat_acc_body_g=%.4f\n", r->max_lat_acc_g, r->max_lat_acc_body_g);
    fprintf(o, "max_yaw_rate_dps=%.3f\n", r->max_yaw_rate_dps);
    fprintf(o, "max_roll_deg=%.3f\n", r->max_roll_deg);
    fprintf(o, "min_fz_n=%.1f\nmin_fz_wheel=%s\n", r->min_fz_n, wfz);
    fprintf(o, "max_slip_deg=%.3f\nmax_slip_wheel=%s\n", r->max_slip_deg, wsl);
    fprintf(o, "lift_off=%d\nlifted_mask=0x%04x\n", r->lift_off ? 1 : 0, (unsigned)r->lifted_mask);
    char wlo[8];
    ms_report_wheel_name(r->lift_off_wheel, wlo, sizeof wlo);
    if (r->lift_off)
        fprintf(o, "lift_off_wheel=%s\nlift_off_t_s=%.3f\nlift_off_total_s=%.3f\n", wlo, r->lift_off_t_s,
                r->lift_off_total_s);
    else
        fprintf(o, "lift_off_wheel=-\nlift_off_t_s=-\nlift_off_total_s=0.000\n");
    fprintf(o, "max_lifted_wheels=%d\n", r->max_lifted_wheels);
    fprintf(o, "stop_contact_mask=0x%04x\n", (unsigned)r->on_stop_mask);
    fprintf(o, "max_steer_L1_deg=%.3f\nmax_steer_R1_deg=%.3f\n", r->max_front_steer_deg[0], r->max_front_steer_deg[1]);
    fprintf(o, "max_rear_steer_deg=%.6f\n", r->max_rear_steer_deg);
    fprintf(o, "rear_authority_min=%.4f\nrear_authority_max=%.4f\n", r->min_rear_authority, r->max_rear_authority);
    fprintf(o, "core_status=0x%04x\ncore_safe_steps=%ld\n", (unsigned)r->core_status, r->core_safe_steps);
    fprintf(o, "final_y_m=%.3f\nfinal_yaw_deg=%.3f\n", r->final_y_m, r->final_yaw_deg);
    fprintf(o, "simulated_s=%.3f\n", r->simulated_s);
    fprintf(o, "\n%s, %.0f km/h: %s (cost %.0f mm)\n", single ? "Single lane change" : "Double lane change",
            opts->speed_mps * 3.6, r->passed ? "PASSED" : "FAILED", r->cost_mm);
    if (r->cost.have_clearance)
        fprintf(o, "  %-34s %10.1f mm (%s, %s, t = %.2f s)\n",
                r->cost.min_clearance_mm >= 0.0 ? "min clearance to a lane edge" : "worst excursion past an edge",
                r->cost.min_clearance_mm, ms_course_corner_name(r->cost.min_clearance_corner),
                ms_course_section_name(r->cost.min_clearance_section), r->min_clearance_t_s);
    fprintf(o, "  %-34s %10.1f %%\n", "max steering (front-left / max)", r->max_steer_pct);
    fprintf(o, "  %-34s %10.2f km/h\n", "min speed", r->min_speed_kmh);
    fprintf(o, "  %-34s %10.1f %%\n", "max throttle demand", r->max_throttle_pct);
    fprintf(o, "  %-34s %10.3f g\n", "max lateral acceleration (CoG)", r->max_lat_acc_g);
    fprintf(o, "  %-34s %10.2f deg/s\n", "max yaw rate", r->max_yaw_rate_dps);
    fprintf(o, "  %-34s %10.2f deg\n", "max roll", r->max_roll_deg);
    fprintf(o, "  %-34s %10.0f N (%s)%s\n", "min tire normal force", r->min_fz_n, wfz, r->lift_off ? " LIFT-OFF" : "");
    if (r->lift_off)
        fprintf(o, "  %-34s %10s    (t = %.3f s; %.3f s airborne, all wheels; at most %d at once)\n",
                "first wheel off the ground", wlo, r->lift_off_t_s, r->lift_off_total_s, r->max_lifted_wheels);
    fprintf(o, "  %-34s %10.2f deg (%s)\n", "max tire slip angle", r->max_slip_deg, wsl);
    fprintf(o, "  %-34s %10.4f deg\n", "max rear-axle command (axles 3-4)", r->max_rear_steer_deg);
}
