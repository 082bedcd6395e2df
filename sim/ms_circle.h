/* ms_circle.h - turning radius from a path: three-point circle (METHOD.md
 * eq. 4.1-4.5) and a streaming least-squares circle (Kasa fit). */
#ifndef MS_CIRCLE_H
#define MS_CIRCLE_H

#include <stddef.h>

typedef enum {
    MS_CIRCLE_OK = 0,
    MS_CIRCLE_E_DEGENERATE   /* collinear or coincident points, or too few points */
} ms_circle_status;

/* Radius (and centre) of the circle through three points, METHOD.md's A..D form. */
ms_circle_status ms_circle_3pt(double x1, double y1, double x2, double y2, double x3, double y3,
                               double *radius, double *cx, double *cy);

/* Streaming least-squares circle: sums relative to the first point (conditioning). */
typedef struct {
    double x0, y0;
    double n, sx, sy, sxx, syy, sxy, sxxx, syyy, sxxy, sxyy;
} ms_circle_fit;

/* Empty accumulator. */
void ms_circle_fit_reset(ms_circle_fit *f);

/* Add one point. */
void ms_circle_fit_add(ms_circle_fit *f, double x, double y);

/* Algebraic (Kasa) least-squares circle of the points added; exact for points on a circle. */
ms_circle_status ms_circle_fit_solve(const ms_circle_fit *f, double *radius, double *cx, double *cy);

#endif
