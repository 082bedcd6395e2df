/* ms_prob_front.c - the radius/slip front as an NSGA-II problem (see ms_prob_front.h). */
#include "ms_prob_front.h"

#include <math.h>

bool ms_prob_front_init(ms_prob_front *f, const ms_vehicle_params *vp, const ms_turn_opts *o)
{
    if (!ms_prob_turn_init(&f->t, vp, o, MS_TURN_FIT_BIASED, 0.5))
        return false;
    ms_prob_turn_problem(&f->t, &f->base);
    return true;
}

static int front_eval(void *ctx, const double *genes, uint64_t seed, double *obj, double *violation)
{
    (void)seed; /* the turn is deterministic */
    const ms_prob_front *f = ctx;
    ms_turn_result res;
    if (ms_prob_turn_simulate(&f->t, genes, NULL, &res) != MS_TURN_OK) {
        obj[MS_FRONT_OBJ_RADIUS] = INFINITY;
        obj[MS_FRONT_OBJ_SLIP] = INFINITY;
        *violation = 1.0;
        return 0;
    }
    obj[MS_FRONT_OBJ_RADIUS] = res.radius_mm;
    obj[MS_FRONT_OBJ_SLIP] = res.max_slip_deg;
    *violation = 0.0;
    return 0;
}

void ms_prob_front_problem(ms_prob_front *f, ms_nsga2_problem *p)
{
    *p = (ms_nsga2_problem){ .base = &f->base, .n_obj = 2, .eval = front_eval, .ctx = f };
}
