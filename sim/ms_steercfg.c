/* ms_steercfg.c - maximum angles -> steering configuration, see ms_steercfg.h. */
#include "ms_steercfg.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_cfgfile.h"
#include "ms_fxbridge.h"
#include "ms_steer_provider.h"
#include "ms_textfile.h"


int ms_maxangle_deg_to_mdeg(double deg, int32_t *mdeg)
{
    if (!isfinite(deg) || fabs(deg) * 1000.0 > (double)MS_MAXANGLE_LIMIT_MDEG)
        return -1;
    const double m = deg * 1000.0;
    if (fabs(m - round(m)) > 1e-6)
        return -2;   /* finer than 0.001 deg: refused, not rounded */
    *mdeg = (int32_t)lround(m);
    return 0;
}

void ms_steercfg_apply(ms_steer_cfg *cfg, const int32_t *thesis_mdeg)
{
    const unsigned n = cfg->n_axles <= MS_MAX_AXLES ? cfg->n_axles : MS_MAX_AXLES;
    ms_config_from_thesis_mdeg(cfg, thesis_mdeg);
    for (unsigned a = 0; a < n; a++)
        cfg->axle[a].steered = !(thesis_mdeg[a] == 0 && thesis_mdeg[n + a] == 0);
}

ms_cfg_error ms_steercfg_for_vehicle(const ms_vehicle_params *vp, const int32_t *thesis_mdeg, ms_steer_cfg *cfg,
                                     ms_cfg_result *cres)
{
    *cfg = ms_cfg_original;
    unsigned n = vp->n_axles;
    if (n < 1 || n > MS_MAX_AXLES)
        n = 1;     /* validation below reports the count */
    cfg->n_axles = vp->n_axles;
    for (unsigned a = 0; a < n; a++) {
        cfg->axle[a] = ms_cfg_original.axle[a < ms_cfg_original.n_axles ? a : ms_cfg_original.n_axles - 1u];
        cfg->axle[a].x_mm = (int32_t)lround((double)vp->axle[a].x_m * 1000.0);
        cfg->axle[a].track_mm = (int32_t)lround((double)vp->axle[a].track_m * 1000.0);
        cfg->axle[a].low_speed_only = 2u * a >= n;   /* the rear half fades out at speed */
        if (n != ms_cfg_original.n_axles) {
            /* another axle count: the reference's per-axle stops do not map onto
             * these axles; every wheel gets the reference's largest stop */
            for (unsigned s = 0; s < MS_WHEELS_PER_AXLE; s++)
                cfg->axle[a].wheel[s] = ms_cfg_original.axle[0].wheel[s];
        }
    }
    if (vp->n_axles >= 1 && vp->n_axles <= MS_MAX_AXLES)
        ms_steercfg_apply(cfg, thesis_mdeg);
    return ms_config_validate(cfg, cres);
}

/* Split text at commas into at most max tokens (copied into buf); the count,
 * or max + 1 when there are more. */
static unsigned split_commas(const char *text, char *buf, size_t buflen, char **tok, unsigned max)
{
    snprintf(buf, buflen, "%s", text);
    unsigned n = 0;
    char *p = buf;
    for (;;) {
        if (n == max)
            return max + 1u;
        tok[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            return n;
        *c = '\0';
        p = c + 1;
    }
}

int ms_steercfg_parse_deg(const char *text, unsigned n_axles, int32_t *mdeg, char *err, size_t errlen)
{
    const unsigned nw = 2u * n_axles;
    char buf[512];
    char *tok[2 * MS_MAX_AXLES + 1];
    if (!text || strlen(text) >= sizeof buf)
        return ms_text_errf(err, errlen, "--angles = '%.40s...' is invalid (allowed: %u comma-separated degrees)",
                    text ? text : "", nw);
    const unsigned n = split_commas(text, buf, sizeof buf, tok, 2u * MS_MAX_AXLES);
    for (unsigned k = 0; k < n && k < 2u * MS_MAX_AXLES; k++) {
        double d;
        int32_t m;
        if (ms_text_number(ms_text_trim(tok[k]), &d) != 0 || ms_maxangle_deg_to_mdeg(d, &m) != 0)
            return ms_text_errf(err, errlen,
                        "--angles = '%s' is invalid: value %u ('%s') (allowed: %u comma-separated maximum angles "
                        "in degrees, each within [-90, 90] with at most 3 decimals, order L1..L%u,R1..R%u)",
                        text, k + 1u, tok[k], nw, n_axles, n_axles);
        if (k < nw)
            mdeg[k] = m;
    }
    if (n != nw)
        return ms_text_errf(err, errlen, "--angles has %s%u values, the vehicle needs %u (L1..L%u,R1..R%u)",
                    n > 2u * MS_MAX_AXLES ? "more than " : "", n > 2u * MS_MAX_AXLES ? n - 1u : n, nw, n_axles,
                    n_axles);
    return 0;
}

int ms_steercfg_parse_mdeg(const char *text, unsigned n_axles, int32_t *mdeg, char *err, size_t errlen)
{
    const unsigned nw = 2u * n_axles;
    char buf[512];
    char *tok[2 * MS_MAX_AXLES + 1];
    if (!text || strlen(text) >= sizeof buf)
        return ms_text_errf(err, errlen, "'%.40s...' is too long (allowed: %u comma-separated integers)", text ? text : "",
                    nw);
    const unsigned n = split_commas(text, buf, sizeof buf, tok, 2u * MS_MAX_AXLES);
    for (unsigned k = 0; k < n && k < 2u * MS_MAX_AXLES; k++) {
        const char *t = ms_text_trim(tok[k]);
        uint64_t u = 0;   /* decimal digits only, after an optional minus */
        const int bad = ms_text_uint(t[0] == '-' ? t + 1 : t, 0, (uint64_t)MS_MAXANGLE_LIMIT_MDEG, &u);
        const long v = t[0] == '-' ? -(long)u : (long)u;
        if (bad)
            return ms_text_errf(err, errlen, "'%s' is not a list of integers in [%d, %d] (value %u: '%s')", text,
                        -MS_MAXANGLE_LIMIT_MDEG, MS_MAXANGLE_LIMIT_MDEG, k + 1u, t);
        if (k < nw)
            mdeg[k] = (int32_t)v;
    }
    if (n != nw)
        return ms_text_errf(err, errlen, "%s%u values given, %u expected (L1..L%u, R1..R%u)",
                    n > 2u * MS_MAX_AXLES ? "more than " : "", n > 2u * MS_MAX_AXLES ? n - 1u : n, nw, n_axles,
                    n_axles);
    return 0;
}

int ms_steercfg_from_args(const char *angles, const char *config, unsigned n_axles, const int32_t *default_mdeg,
                          int32_t *mdeg, char *err, size_t errlen)
{
    const unsigned nw = 2u * n_axles;
    if (angles && config)
        return ms_text_errf(err, errlen, "give --angles or --config, not both");
    if (angles)
        return ms_steercfg_parse_deg(angles, n_axles, mdeg, err, errlen);
    if (config) {
        ms_maxangles ma;
        char ferr[700];
        if (ms_cfgfile_load(config, &ma, ferr, sizeof ferr) != 0)
            return ms_text_errf(err, errlen, "--config: %s", ferr);
        if (ma.n_axles != n_axles)
            return ms_text_errf(err, errlen, "--config %s has %u axles, the vehicle %u", config, (unsigned)ma.n_axles,
                        n_axles);
        memcpy(mdeg, ma.thesis_mdeg, nw * sizeof mdeg[0]);
        return 0;
    }
    if (!default_mdeg)
        return ms_text_errf(err, errlen, "the vehicle has %u axles: give --angles (%u values) or --config", n_axles, nw);
    memcpy(mdeg, default_mdeg, nw * sizeof mdeg[0]);
    return 0;
}

void ms_steercfg_error_text(const ms_steer_cfg *cfg, const ms_cfg_result *cres, char *buf, size_t n)
{
    int k = snprintf(buf, n, "%s: %s", cres->field ? cres->field : "?", ms_config_error_name(cres->code));
    if (cres->code == MS_CFG_E_BEYOND_MECH && cres->axle < cfg->n_axles && k > 0 && (size_t)k < n) {
        const ms_axle_cfg *ax = &cfg->axle[cres->axle];
        const double d = 180.0 / 3.14159265358979323846;
        snprintf(buf + k, n - (size_t)k, " (inner %.3f deg, outer %.3f deg; allowed within +-%.3f / +-%.3f deg)",
                 ms_q29_to_double(ax->max_inner_rad) * d, ms_q29_to_double(ax->max_outer_rad) * d,
                 ms_q29_to_double(ax->wheel[MS_LEFT].mech_limit_rad) * d,
                 ms_q29_to_double(ax->wheel[MS_RIGHT].mech_limit_rad) * d);
    }
}

ms_cfg_error ms_steercfg_local_core(const ms_vehicle_params *vp, const int32_t *thesis_mdeg, uint32_t period_us,
                                    ms_steer_cfg *cfg, ms_cfg_result *cres, ms_steer *core,
                                    ms_steer_init_result *core_rc)
{
    *core_rc = MS_STEER_E_CONFIG;
    const ms_cfg_error e = ms_steercfg_for_vehicle(vp, thesis_mdeg, cfg, cres);
    if (e != MS_CFG_OK)
        return e;
    const ms_steer_params par = ms_steer_provider_params(period_us);
    *core_rc = ms_steer_init(core, cfg, &par);
    return MS_CFG_OK;
}
