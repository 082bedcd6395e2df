/* test_svg.c - the SVG writer: mapping, ticks, escaping, atomic write, and that
 * the output parses (xmllint) and renders (rsvg-convert) when those tools exist. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ms_svg.h"
#include "ms_test.h"
#include "ms_test_files.h"

static char dir[64];

static int file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static void test_mapping(void)
{
    ms_svg s;
    char path[128];
    snprintf(path, sizeof path, "%s/map.svg", dir);
    MS_CHECK(ms_svg_open(&s, path, 400, 300, "map"));
    ms_svg_panel(&s, 50, 20, 300, 200, -10, 10, 0, 4, "t", "x (m)", "y (m)");
    MS_CHECK_NEAR(ms_svg_px(&s, -10), 50, 1e-12);
    MS_CHECK_NEAR(ms_svg_px(&s, 0), 200, 1e-12);
    MS_CHECK_NEAR(ms_svg_px(&s, 10), 350, 1e-12);
    MS_CHECK_NEAR(ms_svg_py(&s, 0), 220, 1e-12);   /* y grows upwards */
    MS_CHECK_NEAR(ms_svg_py(&s, 4), 20, 1e-12);
    MS_CHECK(ms_svg_close(&s));
}

static void test_nice_range(void)
{
    double lo = 0.3, hi = 9.7;
    ms_svg_nice_range(&lo, &hi);
    MS_CHECK_NEAR(lo, 0.0, 1e-12);
    MS_CHECK_NEAR(hi, 10.0, 1e-12);
    lo = -0.013; hi = 0.052;
    ms_svg_nice_range(&lo, &hi);
    MS_CHECK_NEAR(lo, -0.02, 1e-12);
    MS_CHECK_NEAR(hi, 0.06, 1e-12);
    lo = 5.0; hi = 5.0;   /* a constant series still gets a non-empty range */
    ms_svg_nice_range(&lo, &hi);
    MS_CHECK(lo < 5.0 && hi > 5.0);
    lo = INFINITY; hi = -INFINITY;   /* an empty series */
    ms_svg_nice_range(&lo, &hi);
    MS_CHECK(lo < hi);
    const double v[5] = { 3, NAN, -2, 7, 1 };
    lo = INFINITY; hi = -INFINITY;
    ms_svg_extend_range(&lo, &hi, v, 1, 5);
    MS_CHECK_NEAR(lo, -2, 0);
    MS_CHECK_NEAR(hi, 7, 0);
}

/* A full document: every element kind, a legend, a hostile label. */
static void write_demo(const char *path)
{
    ms_svg s;
    double x[50], y[50];
    for (int i = 0; i < 50; i++) {
        x[i] = i;
        y[i] = sin(0.2 * i);
    }
    y[20] = NAN;   /* breaks the line */
    if (!ms_svg_open(&s, path, 800, 600, "demo <1> & \"2\""))
        return;
    ms_svg_panel(&s, 70, 40, 680, 200, 0, 49, -1.5, 1.5, "top", "time (s)", "value (-)");
    ms_svg_band(&s, 10, 30, -0.5, 0.5, "#88cc88", 0.4, "band");
    ms_svg_line(&s, x, 1, y, 1, 50, "#1f77b4", 1.5, NULL, "sin <a&b>");
    ms_svg_line(&s, x, 1, y, 1, 50, "#ff7f0e", 1.0, "4 3", "dashed");
    ms_svg_markers(&s, x, 10, y, 10, 5, "#d62728", 'x', 8, "every 10th");
    ms_svg_legend(&s, 0);
    ms_svg_panel(&s, 70, 330, 680, 200, -5, 5, -5, 5, "bottom", "x (m)", "y (m)");
    ms_svg_circle(&s, 0, 0, 3, "#2ca02c", "6 3", "circle r = 3 m");
    ms_svg_markers(&s, x, 1, y, 1, 3, "#9467bd", 'o', 6, "points");
    ms_svg_text(&s, 0, 0, "middle", "centre");
    ms_svg_legend(&s, 1);
    ms_svg_close(&s);
}

static void test_document(void)
{
    char path[128];
    snprintf(path, sizeof path, "%s/demo.svg", dir);
    write_demo(path);
    MS_CHECK(file_exists(path));
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);   /* renamed, not left behind */
    char *b = ms_test_slurp(path);
    MS_CHECK(b != NULL);
    if (!b)
        return;
    MS_CHECK(strncmp(b, "<?xml", 5) == 0);
    MS_CHECK(strstr(b, "</svg>\n") != NULL);
    MS_CHECK(strstr(b, "sin &lt;a&amp;b&gt;") != NULL);
    MS_CHECK(strstr(b, "demo &lt;1&gt; &amp; &quot;2&quot;") != NULL);
    MS_CHECK(strstr(b, "<a&b>") == NULL);
    MS_CHECK(strstr(b, "time (s)") != NULL);
    MS_CHECK(strstr(b, "<ellipse") != NULL);
    /* the NaN splits each of the two lines into two polylines */
    int n_poly = 0;
    for (const char *q = b; (q = strstr(q, "<polyline")) != NULL; q++)
        n_poly++;
    MS_CHECK_EQ_INT(n_poly, 4);
    free(b);
}

/* The vertices of every simplified line ("<path ... stroke-linejoin ... d="M x y l dx dy ...") in
 * a stream's text, subpath by subpath: v[k] the (x, y) of vertex k, start[p] the first vertex of path p. */
enum { VMAX = 20000, PMAX = 16 };
static size_t parse_lines(const char *t, double (*v)[2], size_t *start, size_t *np)
{
    size_t nv = 0;
    *np = 0;
    for (const char *q = t; (q = strstr(q, "<path")) != NULL; q++) {
        const char *e = strchr(q, '>'), *lj = strstr(q, "stroke-linejoin"), *d = strstr(q, " d=\"M");
        if (!e || !lj || lj > e || !d || d > e || *np >= PMAX)
            continue;
        start[(*np)++] = nv;
        char *p;
        double x = strtod(d + 5, &p), y = strtod(p, &p);
        v[nv][0] = x;
        v[nv++][1] = y;
        if (*p == 'l')
            p++;
        while (*p != '"' && nv < VMAX) {
            x += strtod(p, &p);
            y += strtod(p, &p);
            v[nv][0] = x;
            v[nv++][1] = y;
        }
    }
    start[*np] = nv;
    return nv;
}

static double dist_to_path(double (*v)[2], size_t a, size_t b, double qx, double qy)
{
    double best = INFINITY;
    for (size_t k = a; k < b; k++) {
        const double ax = v[k][0], ay = v[k][1], bx = k + 1 < b ? v[k + 1][0] : ax, by = k + 1 < b ? v[k + 1][1] : ay;
        const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? ((qx - ax) * dx + (qy - ay) * dy) / l2 : 0.0;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        const double dd = hypot(qx - ax - t * dx, qy - ay - t * dy);
        if (dd < best)
            best = dd;
    }
    return best;
}

/* A page's plot (a stream): its lines simplified without losing what shows.  A smooth curve of 2000
 * samples, a one-sample spike, a step and a NaN gap: two paths, far fewer vertices than samples,
 * every sample within MS_SVG_STREAM_TOL_PX + the 0.05 px rounding of the line drawn, the spike's
 * and the last sample's vertices kept; the grid lines and ticks are one path per axis. */
static void test_stream_lines_simplified(void)
{
    enum { N = 2000 };
    static double x[N], y[N], X[N], Y[N];
    for (int i = 0; i < N; i++) {
        x[i] = i * 0.01;
        y[i] = sin(x[i]) + (i == 700 ? 0.4 : 0.0) + (i >= 1200 ? 0.5 : 0.0);
    }
    y[1500] = NAN;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    MS_CHECK(f != NULL);
    if (!f)
        return;
    ms_svg s;
    MS_CHECK(ms_svg_open_stream(&s, f, "t-", 800, 400, "stream"));
    ms_svg_panel(&s, 60, 20, 670, 300, 0, 20, -1.5, 2.0, "t", "time (s)", "y");
    for (int i = 0; i < N; i++) {
        X[i] = ms_svg_px(&s, x[i]);
        Y[i] = ms_svg_py(&s, y[i]);
    }
    ms_svg_line(&s, x, 1, y, 1, N, "#1f77b4", 1.5, NULL, "y");
    MS_CHECK(ms_svg_close(&s));
    fclose(f);
    static double v[VMAX][2];
    size_t start[PMAX + 1], np = 0;
    const size_t nv = parse_lines(buf, v, start, &np);
    double worst = 0.0;
    for (int i = 0; i < N; i++) {
        if (i == 1500)
            continue;
        const size_t p = i < 1500 ? 0 : 1;
        if (p >= np)
            break;
        const double dd = dist_to_path(v, start[p], start[p + 1], X[i], Y[i]);
        if (dd > worst)
            worst = dd;
    }
    printf("# stream line: %d samples -> %zu vertices in %zu paths, worst deviation %.3f px, %zu bytes\n", N, nv, np,
           worst, len);
    MS_CHECK_EQ_INT((int)np, 2);
    MS_CHECK_MSG(nv > 10 && nv < N / 4, "%zu vertices for %d samples", nv, N);
    MS_CHECK_MSG(worst <= MS_SVG_STREAM_TOL_PX + 0.0708, "a sample %.3f px from the line drawn", worst);
    /* the spike's tip and the last sample are vertices (to the tenth of a pixel) */
    int spike = 0, last = 0;
    for (size_t k = 0; k < nv; k++) {
        spike |= fabs(v[k][0] - X[700]) < 0.051 && fabs(v[k][1] - Y[700]) < 0.051;
        last |= fabs(v[k][0] - X[N - 1]) < 0.051 && fabs(v[k][1] - Y[N - 1]) < 0.051;
    }
    MS_CHECK(spike && last);
    /* one grid path per axis, no grid line of its own */
    int grid = 0;
    for (const char *q = buf; (q = strstr(q, "stroke=\"#dddddd\"")) != NULL; q++)
        grid++;
    MS_CHECK_EQ_INT(grid, 2);
    MS_CHECK(strstr(buf, "<line x1") == NULL || strstr(strstr(buf, "<line x1"), "#dddddd") == NULL);
    free(buf);
}

static void test_open_failure(void)
{
    ms_svg s;
    MS_CHECK(!ms_svg_open(&s, "/nonexistent-dir-ms/x.svg", 100, 100, "x"));
    /* every later call is a harmless no-op */
    ms_svg_panel(&s, 0, 0, 10, 10, 0, 1, 0, 1, "t", "x", "y");
    MS_CHECK(!ms_svg_close(&s));
}

static void test_xml_well_formed(void)
{
    if (!ms_test_tool_exists("xmllint")) {
        ms_test_skip("xmllint not installed (apt-get install libxml2-utils)");
        return;
    }
    char path[128], cmd[300];
    snprintf(path, sizeof path, "%s/demo.svg", dir);
    write_demo(path);
    snprintf(cmd, sizeof cmd, "xmllint --noout '%s'", path);
    MS_CHECK_MSG(system(cmd) == 0, "xmllint rejects %s", path);
}

static void test_renders(void)
{
    if (!ms_test_tool_exists("rsvg-convert")) {
        ms_test_skip("rsvg-convert not installed (apt-get install librsvg2-bin)");
        return;
    }
    char path[128], png[140], cmd[400];
    snprintf(path, sizeof path, "%s/demo.svg", dir);
    snprintf(png, sizeof png, "%s/demo.png", dir);
    write_demo(path);
    snprintf(cmd, sizeof cmd, "rsvg-convert -o '%s' '%s' 2>&1", png, path);
    MS_CHECK_MSG(system(cmd) == 0, "rsvg-convert failed on %s", path);
    struct stat st;
    MS_CHECK(stat(png, &st) == 0 && st.st_size > 1000);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/ms_svg_test.XXXXXX");
    if (!mkdtemp(dir)) {
        printf("FAIL test_svg: cannot create a temp directory\n");
        return 1;
    }
    MS_RUN(test_mapping);
    MS_RUN(test_nice_range);
    MS_RUN(test_document);
    MS_RUN(test_open_failure);
    MS_RUN(test_stream_lines_simplified);
    MS_RUN(test_xml_well_formed);
    MS_RUN(test_renders);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
    return ms_test_finish();
}
