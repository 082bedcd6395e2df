/* ms_circle.c - three-point and least-squares circles, see ms_circle.h. */
#include "ms_circle.h"

#include <math.h>

ms_circle_status ms_circle_3pt(double x1, double y1, double x2, double y2, double x3, double y3,
                               double *radius, double *cx, double *cy)
{
    /* METHOD.md eq. 4.1-4.5 are translation invariant; evaluating them relative
     * to the first point keeps the squares small (a path far from the origin
     * would otherwise lose digits to cancellation). */
    double ax = 0.0, ay = 0.0, bx = x2 - x1, by = y2 - y1, qx = x3 - x1, qy = y3 - y1;
    double s1 = ax * ax + ay * ay, s2 = bx * bx + by * by, s3 = qx * qx + qy * qy;
    double A = ax * (by - qy) - ay * (bx - qx) + bx * qy - qx * by;
    double B = s1 * (qy - by) + s2 * (ay - qy) + s3 * (by - ay);
    double C = s1 * (qx - bx) + s2 * (ax - qx) + s3 * (bx - ax);
    double D = s1 * (qx * by - bx * qy) + s2 * (ax * qy - qx * ay) + s3 * (bx * ay - ax * by);
    double scale = s2 > s3 ? s2 : s3;
    if (!(fabs(A) > 1e-12 * scale) || !(scale > 0.0))
        return MS_CIRCLE_E_DEGENERATE;
    double q = (B * B + C * C - 4.0 * A * D) / (4.0 * A * A);
    if (!(q >= 0.0) || !isfinite(q))
        return MS_CIRCLE_E_DEGENERATE;
    *radius = sqrt(q);
    /* centre from the perpendicular bisectors (relative to the first point) */
    double den = 2.0 * (bx * qy - by * qx);
    if (cx)
        *cx = x1 + (qy * s2 - by * s3) / den;
    if (cy)
        *cy = y1 + (bx * s3 - qx * s2) / den;
    return MS_CIRCLE_OK;
}

void ms_circle_fit_reset(ms_circle_fit *f)
{
    *f = (ms_circle_fit){ 0 };
}

void ms_circle_fit_add(ms_circle_fit *f, double x, double y)
{
    if (f->n == 0.0) {
        f->x0 = x;
        f->y0 = y;
    }
    double u = x - f->x0, v = y - f->y0;
    f->n += 1.0;
    f->sx += u;
    f->sy += v;
    f->sxx += u * u;
    f->syy += v * v;
    f->sxy += u * v;
    f->sxxx += u * u * u;
    f->syyy += v * v * v;
    f->sxxy += u * u * v;
    f->sxyy += u * v * v;
}

ms_circle_status ms_circle_fit_solve(const ms_circle_fit *f, double *radius, double *cx, double *cy)
{
    if (f->n < 3.0)
        return MS_CIRCLE_E_DEGENERATE;
    /* Kasa: minimise sum (u^2 + v^2 + D u + E v + F)^2.  Centring on the mean
     * reduces the normal equations to 2x2 in the central moments. */
    double n = f->n, mu = f->sx / n, mv = f->sy / n;
    double suu = f->sxx - n * mu * mu, svv = f->syy - n * mv * mv, suv = f->sxy - n * mu * mv;
    /* third central moments from the raw ones */
    double suuu = f->sxxx - 3.0 * mu * f->sxx + 2.0 * n * mu * mu * mu;
    double svvv = f->syyy - 3.0 * mv * f->syy + 2.0 * n * mv * mv * mv;
    double suuv = f->sxxy - 2.0 * mu * f->sxy - mv * f->sxx + 2.0 * n * mu * mu * mv;
    double suvv = f->sxyy - 2.0 * mv * f->sxy - mu * f->syy + 2.0 * n * mu * mv * mv;
    double det = suu * svv - suv * suv;
    if (!(fabs(det) > 1e-12 * (suu * svv + 1e-300)) || !(suu > 0.0) || !(svv > 0.0))
        return MS_CIRCLE_E_DEGENERATE;
    double r1 = 0.5 * (suuu + suvv), r2 = 0.5 * (svvv + suuv);
    double uc = (r1 * svv - suv * r2) / det;
    double vc = (suu * r2 - suv * r1) / det;
    double q = uc * uc + vc * vc + (suu + svv) / n;
    if (!(q > 0.0) || !isfinite(q))
        return MS_CIRCLE_E_DEGENERATE;
    *radius = sqrt(q);
    if (cx)
        *cx = f->x0 + mu + uc;
    if (cy)
        *cy = f->y0 + mv + vc;
    return MS_CIRCLE_OK;
}
