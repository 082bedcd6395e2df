/* ms_front_html.c - the front's report page and its front plot (see ms_front_html.h). */
#include "ms_front_html.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_plots.h"
#include "ms_report.h"
#include "ms_svg.h"

static const char *const verdict_color[3] = { "#1f77b4", "#2ca02c", "#d62728" }; /* unchecked, passed, failed */

static int verdict(const ms_front_html_point *p) { return !p->checked ? 0 : (p->dlc_passed ? 1 : 2); }

/* Text content and attribute values. */
static void esc(FILE *f, const char *t)
{
    for (const char *c = t ? t : ""; *c; c++) {
        switch (*c) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default:
            if ((unsigned char)*c >= 0x20 || *c == '\n' || *c == '\t')
                fputc(*c, f);
        }
    }
}

/* ---- the front plot ---------------------------------------------------------------------- */

#define FW 1000
#define FH 560
#define PX 90.0
#define PY 50.0
#define PW 600.0
#define PH 440.0

/* Draw the front into an open document s (a file, or a stream inside the page when `page`). */
static void draw_front(ms_svg *s, const ms_front_html *h, const ms_front_html_point *pts, int page)
{
    const uint32_t n = h->n_points;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (uint32_t i = 0; i < n; i++) {
        ms_svg_extend_range(&xlo, &xhi, &pts[i].radius_mm, 1, 1);
        ms_svg_extend_range(&ylo, &yhi, &pts[i].max_slip_deg, 1, 1);
    }
    if (h->have_original) {
        ms_svg_extend_range(&xlo, &xhi, &h->orig_radius_mm, 1, 1);
        ms_svg_extend_range(&ylo, &yhi, &h->orig_slip_deg, 1, 1);
    }
    for (uint32_t m = 0; m < h->n_marks; m++) {
        ms_svg_extend_range(&xlo, &xhi, &h->marks[m].radius_mm, 1, 1);
        ms_svg_extend_range(&ylo, &yhi, &h->marks[m].max_slip_deg, 1, 1);
    }
    ms_svg_nice_range(&xlo, &xhi);
    ms_svg_nice_range(&ylo, &yhi);
    ms_svg_panel(s, PX, PY, PW, PH, xlo, xhi, ylo, yhi, "the radius / slip trade-off: the front",
                 "curb-to-curb radius (mm), 10 km/h steady turn", "max tire slip (deg)");
    FILE *f = s->f;
    if (!f)
        return;
    /* the dominated region's boundary: the staircase through the front */
    if (n > 0) {
        fprintf(f, "<path class=\"stairs\" d=\"M%.2f %.2f", ms_svg_px(s, pts[0].radius_mm), PY);
        for (uint32_t i = 0; i < n; i++) {
            fprintf(f, " L%.2f %.2f", ms_svg_px(s, pts[i].radius_mm), ms_svg_py(s, pts[i].max_slip_deg));
            const double next = i + 1u < n ? ms_svg_px(s, pts[i + 1u].radius_mm) : PX + PW;
            fprintf(f, " L%.2f %.2f", next, ms_svg_py(s, pts[i].max_slip_deg));
        }
        fprintf(f, "\" fill=\"none\" stroke=\"#9ecae1\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n");
    }
    if (h->have_original) {
        const double X = ms_svg_px(s, h->orig_radius_mm), Y = ms_svg_py(s, h->orig_slip_deg);
        fprintf(f, "<g class=\"orig\"><path d=\"M%.2f %.2f l12 12 m0 -12 l-12 12\" stroke=\"#000\" stroke-width=\"2.5\"/>"
                   "<text x=\"%.2f\" y=\"%.2f\" font-size=\"12\">original (METHOD.md 1.1)</text><title>original "
                   "configuration: %.1f mm, %.3f deg</title></g>\n",
                X - 6, Y - 6, X + 10, Y - 8, h->orig_radius_mm, h->orig_slip_deg);
    }
    for (uint32_t m = 0; m < h->n_marks; m++) {
        const ms_front_html_mark *k = &h->marks[m];
        if (!isfinite(k->radius_mm) || !isfinite(k->max_slip_deg))
            continue;
        const double X = ms_svg_px(s, k->radius_mm), Y = ms_svg_py(s, k->max_slip_deg);
        fprintf(f, "<g class=\"mark\"><path d=\"M%.2f %.2f l7 7 l-7 7 l-7 -7 z\" fill=\"#ff7f0e\" fill-opacity=\"0.8\" "
                   "stroke=\"#000\" stroke-width=\"0.8\"/><text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" "
                   "fill=\"#a05000\">b1 %.2f</text><title>bias sweep b1 %.2f: %.1f mm, %.3f deg (%s)</title></g>\n",
                X, Y - 7, X + 9, Y + 13, k->b1, k->b1, k->radius_mm, k->max_slip_deg,
                k->on_front ? "on the front" : k->dominated ? "dominated by the front" : "beyond the front");
    }
    for (uint32_t i = 0; i < n; i++) {
        const ms_front_html_point *p = &pts[i];
        const double X = ms_svg_px(s, p->radius_mm), Y = ms_svg_py(s, p->max_slip_deg);
        const int v = verdict(p);
        fprintf(f, "<circle class=\"pt\" data-k=\"%u\" cx=\"%.2f\" cy=\"%.2f\" r=\"6\" fill=\"%s\" stroke=\"#000\" "
                   "stroke-width=\"0.8\"%s><title>point %u: %.1f mm, %.3f deg%s</title></circle>\n",
                i + 1u, X, Y, verdict_color[v], page ? " tabindex=\"0\"" : "", i + 1u, p->radius_mm, p->max_slip_deg,
                v == 0 ? "" : v == 1 ? ", lane change passed" : ", lane change failed");
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\" fill=\"#444\">%u</text>\n", X + 7, Y - 5, i + 1u);
    }
    /* legend, right of the panel */
    const double lx = PX + PW + 20;
    double ly = PY + 10;
    static const char *const vname[3] = { "front point (no lane-change check)", "front point: lane change passed",
                                          "front point: lane change failed" };
    for (int v = 0; v < 3; v++, ly += 20)
        fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"%s\" stroke=\"#000\" stroke-width=\"0.8\"/>"
                   "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">%s</text>\n", lx + 6, ly, verdict_color[v], lx + 18,
                ly + 4, vname[v]);
    fprintf(f, "<path d=\"M%.1f %.1f l7 7 l-7 7 l-7 -7 z\" fill=\"#ff7f0e\" stroke=\"#000\" stroke-width=\"0.8\"/>"
               "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">bias-sweep result</text>\n", lx + 6, ly - 7, lx + 18, ly + 4);
    ly += 20;
    fprintf(f, "<path d=\"M%.1f %.1f l12 12 m0 -12 l-12 12\" stroke=\"#000\" stroke-width=\"2.5\"/>"
               "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">original configuration</text>\n", lx, ly - 6, lx + 18,
            ly + 4);
    ly += 30;
    char line[160];
    snprintf(line, sizeof line, "%u points; hypervolume %.1f mm deg", n, h->hypervolume);
    ms_svg_text_px(s, lx, ly, "start", 11, line);
    snprintf(line, sizeof line, "(reference %.0f mm, %.2f deg)", h->hv_ref_radius_mm, h->hv_ref_slip_deg);
    ms_svg_text_px(s, lx, ly + 15, "start", 11, line);
}

static int fetch_points(const ms_front_html *h, ms_front_html_point *pts, ms_turn_result *turns, ms_dlc_result *dlcs,
                        ms_lane_params *lps)
{
    for (uint32_t i = 0; i < h->n_points; i++) {
        if (h->point(h->ctx, i, 0, &pts[i]))
            return -1;
        /* the callback's data may be reused: keep copies */
        turns[i] = *pts[i].turn;
        pts[i].turn = &turns[i];
        if (pts[i].checked) {
            dlcs[i] = *pts[i].dlc;
            lps[i] = *pts[i].lp;
            pts[i].dlc = &dlcs[i];
            pts[i].lp = &lps[i];
        }
        pts[i].turn_trace = pts[i].dlc_trace = NULL;
    }
    return 0;
}

typedef struct {
    ms_front_html_point *pts;
    ms_turn_result *turns;
    ms_dlc_result *dlcs;
    ms_lane_params *lps;
} point_store;

static int store_alloc(point_store *ps, uint32_t n)
{
    ps->pts = calloc(n + 1u, sizeof *ps->pts);
    ps->turns = calloc(n + 1u, sizeof *ps->turns);
    ps->dlcs = calloc(n + 1u, sizeof *ps->dlcs);
    ps->lps = calloc(n + 1u, sizeof *ps->lps);
    return ps->pts && ps->turns && ps->dlcs && ps->lps ? 0 : -1;
}

static void store_free(point_store *ps)
{
    free(ps->pts);
    free(ps->turns);
    free(ps->dlcs);
    free(ps->lps);
}

int ms_front_svg_write(const char *path, const ms_front_html *h, char *err, size_t errlen)
{
    point_store ps;
    if (store_alloc(&ps, h->n_points) || fetch_points(h, ps.pts, ps.turns, ps.dlcs, ps.lps)) {
        store_free(&ps);
        snprintf(err, errlen, "%s: out of memory or a point failed", path);
        return -1;
    }
    ms_svg s;
    int rc = -1;
    if (ms_svg_open(&s, path, FW, FH, h->title)) {
        draw_front(&s, h, ps.pts, 0);
        rc = ms_svg_close(&s) ? 0 : -1;
    }
    if (rc)
        snprintf(err, errlen, "%s: write failed (file not created)", path);
    store_free(&ps);
    return rc;
}

/* ---- the page ------------------------------------------------------------------------------ */

static const char page_css[] =
    "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:1.2em 2em;color:#222;max-width:1400px}\n"
    "h1{font-size:1.4em}h2{font-size:1.15em;margin-top:1.4em}\n"
    "svg{max-width:100%;height:auto}\n"
    "#front circle.pt{cursor:pointer}#front circle.pt.sel{stroke:#000;stroke-width:3}\n"
    "table{border-collapse:collapse;font-size:0.85em}th,td{border:1px solid #ccc;padding:2px 6px;text-align:right}\n"
    "th{background:#eee;cursor:pointer;user-select:none;white-space:nowrap}th[aria-sort=ascending]::after{content:' \\25B2'}\n"
    "th[aria-sort=descending]::after{content:' \\25BC'}tbody tr{cursor:pointer}tbody tr:hover{background:#f4f8ff}\n"
    "tr.sel{background:#fff3c4!important}td.pass{color:#207020;font-weight:bold}td.fail{color:#b02020;font-weight:bold}\n"
    "code{background:#f4f4f4;padding:1px 4px}#detail{border:1px solid #ccc;padding:0.6em 1em;margin:1em 0;background:#fcfcfc}\n"
    "#selfcheck{color:#888;font-size:0.8em}dl{display:grid;grid-template-columns:max-content auto;gap:2px 1em}\n"
    "#detail dl{grid-template-columns:repeat(4,max-content minmax(6em,max-content))}\n"
    "dt{font-weight:bold}dd{margin:0}\n";

/* The error collector runs first, so an error in the page's own script is counted too. */
static const char page_head_js[] =
    "window.msErrors=[];window.addEventListener('error',function(e){window.msErrors.push(String(e.message||e));});\n";

/* The page's script, in parts (a C string literal is kept below 4095 characters). */
static const char *const page_js[] = {
    "(function(){\n"
    "'use strict';\n"
    "var tbody=document.querySelector('#points tbody');\n"
    "var heads=document.querySelectorAll('#points thead th');\n"
    "function val(td){var v=td.getAttribute('data-v');return v===null?null:(v===''?NaN:Number(v));}\n"
    "function sortBy(col,dir){\n"
    "  var rows=Array.prototype.slice.call(tbody.rows);\n"
    "  var num=heads[col].getAttribute('data-type')==='num';\n"
    "  rows.sort(function(a,b){\n"
    "    var x,y,c;\n"
    "    if(num){x=val(a.cells[col]);y=val(b.cells[col]);\n"
    "      if(isNaN(x)&&isNaN(y))c=0;else if(isNaN(x))c=1;else if(isNaN(y))c=-1;else c=x<y?-1:(x>y?1:0);\n"
    "      if(isNaN(x)||isNaN(y))return c!==0?c:Number(a.dataset.k)-Number(b.dataset.k);}\n"
    "    else{x=a.cells[col].textContent;y=b.cells[col].textContent;c=x<y?-1:(x>y?1:0);}\n"
    "    c=c*dir;return c!==0?c:Number(a.dataset.k)-Number(b.dataset.k);});\n"
    "  rows.forEach(function(r){tbody.appendChild(r);});\n"
    "  for(var i=0;i<heads.length;i++)heads[i].removeAttribute('aria-sort');\n"
    "  heads[col].setAttribute('aria-sort',dir>0?'ascending':'descending');\n"
    "}\n"
    "Array.prototype.forEach.call(heads,function(th,i){th.addEventListener('click',function(){\n"
    "  sortBy(i,th.getAttribute('aria-sort')==='ascending'?-1:1);});});\n"
    "function select(k){\n"
    "  var row=tbody.querySelector('tr[data-k=\"'+k+'\"]');if(!row)return false;\n"
    "  Array.prototype.forEach.call(document.querySelectorAll('.sel'),function(e){e.classList.remove('sel');});\n"
    "  row.classList.add('sel');var c=document.querySelector('#front circle.pt[data-k=\"'+k+'\"]');if(c)c.classList.add('sel');\n"
    "  var d=document.getElementById('detail');d.textContent='';\n"
    "  var h=document.createElement('h2');h.textContent='Point '+k;d.appendChild(h);\n"
    "  var dl=document.createElement('dl');\n"
    "  for(var i=0;i<heads.length;i++){var dt=document.createElement('dt');dt.textContent=heads[i].textContent;\n"
    "    var dd=document.createElement('dd');dd.textContent=row.cells[i].textContent;dl.appendChild(dt);dl.appendChild(dd);}\n"
    "  var info=document.getElementById('info-'+k);\n"
    "  d.appendChild(dl);if(info)d.appendChild(info.content.cloneNode(true));\n"
    "  ['turn','dlc'].forEach(function(w){var t=document.getElementById(w+'-'+k);\n"
    "    if(t){var p=document.createElement('div');p.className='plot '+w;p.appendChild(t.content.cloneNode(true));d.appendChild(p);}});\n"
    "  return true;\n"
    "}\n"
    ,
    "window.msSelect=select;\n"
    "Array.prototype.forEach.call(document.querySelectorAll('#front circle.pt'),function(c){\n"
    "  c.addEventListener('click',function(){select(c.getAttribute('data-k'));document.getElementById('detail').scrollIntoView();});\n"
    "  c.addEventListener('keydown',function(e){if(e.key==='Enter')select(c.getAttribute('data-k'));});});\n"
    "Array.prototype.forEach.call(tbody.rows,function(r){r.addEventListener('click',function(){select(r.dataset.k);});});\n"
    ,
    /* the page's own check */
    "function selfcheck(){\n"
    "  var out={};var ok=true;var why=[];\n"
    "  try{\n"
    "    var n=Number(document.body.getAttribute('data-points'));\n"
    "    var box=document.getElementById('front').getAttribute('data-plot').split(' ').map(Number);\n"
    "    var seen={};var drawn=0;\n"
    "    Array.prototype.forEach.call(document.querySelectorAll('#front circle.pt'),function(c){\n"
    "      var x=Number(c.getAttribute('cx')),y=Number(c.getAttribute('cy'));var k=c.getAttribute('data-k');\n"
    "      if(isFinite(x)&&isFinite(y)&&x>=box[0]-0.01&&x<=box[0]+box[2]+0.01&&y>=box[1]-0.01&&y<=box[1]+box[3]+0.01&&!seen[k]){seen[k]=1;drawn++;}});\n"
    "    out.points=n;out.drawn=drawn;if(drawn!==n||n<1){ok=false;why.push('drawn');}\n"
    "    out.rows=tbody.rows.length;if(out.rows!==n){ok=false;why.push('rows');}\n"
    "    var tpl=0,need=0;for(var k=1;k<=n;k++){var row=tbody.querySelector('tr[data-k=\"'+k+'\"]');\n"
    "      need+=row&&row.getAttribute('data-checked')==='1'?2:1;\n"
    "      if(document.getElementById('turn-'+k)&&document.getElementById('turn-'+k).content.querySelector('svg'))tpl++;\n"
    "      if(document.getElementById('dlc-'+k)&&document.getElementById('dlc-'+k).content.querySelector('svg'))tpl++;}\n"
    "    out.plots=tpl;if(tpl!==need){ok=false;why.push('plots');}\n"
    "    var sortable=0;\n"
    "    for(var col=0;col<heads.length;col++){var good=true;\n"
    "      [1,-1].forEach(function(dir){sortBy(col,dir);var num=heads[col].getAttribute('data-type')==='num';\n"
    "        for(var r=1;r<tbody.rows.length;r++){var a=tbody.rows[r-1].cells[col],b=tbody.rows[r].cells[col];\n"
    "          if(num){var x=val(a),y=val(b);if(!isNaN(x)&&!isNaN(y)&&(x-y)*dir>0)good=false;if(isNaN(x)&&!isNaN(y))good=false;}\n"
    "          else if((a.textContent>b.textContent?1:(a.textContent<b.textContent?-1:0))*dir>0)good=false;}});\n"
    "      if(good)sortable++;}\n"
    ,
    "    sortBy(0,1);out.columns=heads.length;out.sortable=sortable;if(sortable!==heads.length){ok=false;why.push('sort');}\n"
    "    var opened=select(1)&&document.querySelector('#detail .plot.turn svg')!==null;\n"
    "    if(tbody.rows[0].getAttribute('data-checked')==='1')opened=opened&&document.querySelector('#detail .plot.dlc svg')!==null;\n"
    "    out.opened=opened?1:0;if(!opened){ok=false;why.push('open');}\n"
    "    var d=document.getElementById('detail');d.textContent='Click a point of the front or a row of the table for its angles, figures and plots.';\n"
    "    Array.prototype.forEach.call(document.querySelectorAll('.sel'),function(e){e.classList.remove('sel');});\n"
    "    out.marks=document.querySelectorAll('#front g.mark').length;\n"
    "    if(out.marks!==Number(document.body.getAttribute('data-marks'))){ok=false;why.push('marks');}\n"
    "    out.original=document.querySelectorAll('#front g.orig').length;\n"
    "    if(out.original!==Number(document.body.getAttribute('data-original'))){ok=false;why.push('original');}\n"
    "  }catch(e){window.msErrors.push(String(e&&e.message||e));}\n"
    "  out.errors=window.msErrors.length;if(out.errors){ok=false;why.push('errors');}\n"
    "  var s='selfcheck result='+(ok?'ok':'fail');for(var key in out)s+=' '+key+'='+out[key];\n"
    "  if(why.length)s+=' failed='+why.join(',');if(window.msErrors.length)s+=' first_error='+JSON.stringify(window.msErrors[0]);\n"
    "  document.getElementById('selfcheck').textContent=s;\n"
    "}\n"
    "selfcheck();\n"
    /* a link to a point: report.html#point-K opens it */
    "function fromHash(){var m=/^#point-(\\d+)$/.exec(location.hash);if(m)select(m[1]);}\n"
    "window.addEventListener('hashchange',fromHash);fromHash();\n"
    "})();\n",
    NULL,
};

/* A table cell: numeric (sort value data-v, shown with `dec` decimals; NaN = empty) or text. */
static void td_num(FILE *f, double v, int dec)
{
    if (isfinite(v))
        fprintf(f, "<td data-v=\"%.17g\">%.*f</td>", v, dec, v);
    else
        fprintf(f, "<td data-v=\"\"></td>");
}

static void td_text(FILE *f, const char *cls, const char *t)
{
    fprintf(f, "<td%s%s%s>", cls ? " class=\"" : "", cls ? cls : "", cls ? "\"" : "");
    esc(f, t);
    fputs("</td>", f);
}

static const struct {
    const char *name;
    int num;
} cols[] = {
    {"k", 1}, {"radius (mm)", 1}, {"max slip (deg)", 1}, {"L1", 1}, {"L2", 1}, {"L3", 1}, {"L4", 1}, {"R1", 1},
    {"R2", 1}, {"R3", 1}, {"R4", 1}, {"slip at", 0}, {"lane change", 0}, {"cost (mm)", 1}, {"min clearance (mm)", 1},
    {"lift-off", 0}, {"max steer (%)", 1}, {"max a_y (g)", 1}, {"max yaw rate (deg/s)", 1}, {"max roll (deg)", 1},
    {"min Fz (N)", 1}, {"max slip in lane change (deg)", 1}, {"lane changes searched", 1},
};

static void table_row(FILE *f, uint32_t k, const ms_front_html_point *p)
{
    char wl[8];
    fprintf(f, "<tr data-k=\"%u\" data-checked=\"%d\">", k, p->checked ? 1 : 0);
    td_num(f, (double)k, 0);
    td_num(f, p->radius_mm, 1);
    td_num(f, p->max_slip_deg, 3);
    for (int j = 0; j < 8; j++)
        td_num(f, p->angles_deg[j], 1);
    td_text(f, NULL, ms_report_wheel_name(p->turn->max_slip_wheel, wl, sizeof wl));
    if (p->checked) {
        const ms_dlc_result *r = p->dlc;
        td_text(f, p->dlc_passed ? "pass" : "fail", p->dlc_passed ? "passed" : "failed");
        td_num(f, r->cost_mm, 1);
        td_num(f, r->cost.have_clearance ? r->cost.min_clearance_mm : NAN, 1);
        td_text(f, NULL, r->lift_off ? ms_report_wheel_name(r->lift_off_wheel, wl, sizeof wl) : "none");
        td_num(f, r->max_steer_pct, 1);
        td_num(f, r->max_lat_acc_g, 3);
        td_num(f, r->max_yaw_rate_dps, 2);
        td_num(f, r->max_roll_deg, 2);
        td_num(f, r->min_fz_n, 0);
        td_num(f, r->max_slip_deg, 2);
        td_num(f, (double)p->dlc_evaluations, 0);
    } else {
        td_text(f, NULL, "not checked");
        for (int j = 0; j < 10; j++)
            td_num(f, NAN, 0); /* cost .. lane changes: empty (sorted last) */
    }
    fputs("</tr>\n", f);
}

int ms_front_html_write(const char *path, const ms_front_html *h, char *err, size_t errlen)
{
    const uint32_t n = h->n_points;
    point_store ps;
    if (store_alloc(&ps, n) || fetch_points(h, ps.pts, ps.turns, ps.dlcs, ps.lps)) {
        store_free(&ps);
        snprintf(err, errlen, "%s: out of memory or a point failed", path);
        return -1;
    }
    ms_atomic_file af;
    if (ms_atomic_open(&af, path)) {
        store_free(&ps);
        snprintf(err, errlen, "%s: cannot create its temp file", path);
        return -1;
    }
    FILE *f = af.f;
    uint32_t checked = 0, passed = 0;
    for (uint32_t i = 0; i < n; i++) {
        checked += ps.pts[i].checked;
        passed += ps.pts[i].checked && ps.pts[i].dlc_passed;
    }
    uint32_t drawn_marks = 0;
    for (uint32_t m = 0; m < h->n_marks; m++)
        drawn_marks += isfinite(h->marks[m].radius_mm) && isfinite(h->marks[m].max_slip_deg);
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", f);
    esc(f, h->title);
    fprintf(f, "</title>\n<style>\n%s</style>\n<script>\n%s</script>\n</head>\n", page_css, page_head_js);
    fprintf(f, "<body data-points=\"%u\" data-marks=\"%u\" data-original=\"%d\">\n<h1>", n, drawn_marks,
            h->have_original ? 1 : 0);
    esc(f, h->title);
    fputs("</h1>\n<p>", f);
    esc(f, h->settings_text);
    fputs("</p>\n", f);
    if (h->command) {
        fputs("<p>Made by <code>", f);
        esc(f, h->command);
        fputs("</code>.</p>\n", f);
    }
    fprintf(f, "<p><b>%u</b> points on the front; hypervolume %.1f mm&middot;deg against the reference point %.0f mm, "
               "%.2f deg.", n, h->hypervolume, h->hv_ref_radius_mm, h->hv_ref_slip_deg);
    if (checked)
        fprintf(f, " Lane change (NATO double lane change, 80 km/h): <b>%u of %u</b> points passed.", passed, checked);
    if (h->have_original)
        fprintf(f, " The original configuration (METHOD.md 1.1): %.1f mm, %.3f deg.", h->orig_radius_mm,
                h->orig_slip_deg);
    /* the plot area in the front plot's own units, for the page's check of every point */
    fprintf(f, "</p>\n<div id=\"front\" data-plot=\"%.0f %.0f %.0f %.0f\">\n", PX, PY, PW, PH);
    ms_svg s;
    int bad = 0;
    if (ms_svg_open_stream(&s, f, "front-", FW, FH, h->title)) {
        draw_front(&s, h, ps.pts, 1);
        bad |= !ms_svg_close(&s);
    } else {
        bad = 1;
    }
    fputs("</div>\n", f);
    fputs("<div id=\"detail\">Click a point of the front or a row of the table for its angles, figures and plots.</div>\n",
          f);
    fputs("<h2>Every point (click a column to sort)</h2>\n<table id=\"points\">\n<thead><tr>", f);
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) {
        fprintf(f, "<th data-type=\"%s\">", cols[c].num ? "num" : "text");
        esc(f, cols[c].name);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (uint32_t i = 0; i < n; i++)
        table_row(f, i + 1u, &ps.pts[i]);
    fputs("</tbody>\n</table>\n", f);
    fputs("<p>Angles: maximum steer angles in degrees, left turn, thesis signs (METHOD.md 1.1). Radius and slip: the "
          "full 50 s steady turn at 10 km/h (METHOD.md 3). Lane change: steeropt dlc's search (its GA, then its "
          "refinement) on the overall-width course (METHOD.md 5), its best function's whole 20 s run.</p>\n",
          f);
    /* per point: its eq. 5.1 function, its plots (inert until asked for) */
    char msg[512], idp[32];
    for (uint32_t i = 0; i < n && !bad; i++) {
        ms_front_html_point p;
        if (h->point(h->ctx, i, 1, &p)) {
            bad = 1;
            break;
        }
        const uint32_t k = i + 1u;
        fprintf(f, "<template id=\"info-%u\"><p>", k);
        fprintf(f, "Configuration file: <code>front_%u/best.cfg</code>.", k);
        if (p.checked) {
            double v[MS_LANE_N_PARAMS];
            ms_lane_params_to_array(p.lp, v);
            fprintf(f, " Lane-change function (eq. 5.1, a1,b1,c1,d1,a2,b2,c2,d2): <code>");
            for (int j = 0; j < MS_LANE_N_PARAMS; j++)
                fprintf(f, "%.*f%s", p.param_decimals, v[j], j + 1 < MS_LANE_N_PARAMS ? "," : "");
            fprintf(f, "</code>; replay: <code>steersim dlc --config front_%u/best.cfg --params ", k);
            for (int j = 0; j < MS_LANE_N_PARAMS; j++)
                fprintf(f, "%.*f%s", p.param_decimals, v[j], j + 1 < MS_LANE_N_PARAMS ? "," : "");
            fputs("</code>", f);
        }
        fputs("</p></template>\n", f);
        snprintf(idp, sizeof idp, "t%u-", k);
        fprintf(f, "<template id=\"turn-%u\">\n", k);
        snprintf(msg, sizeof msg, "point %u: steady turn", k);
        if (ms_plot_turn_svg_stream(f, idp, p.turn_trace, p.turn, h->vp, h->turn_window_start_s, msg, err, errlen))
            bad = 1;
        fputs("</template>\n", f);
        if (p.checked) {
            snprintf(idp, sizeof idp, "d%u-", k);
            fprintf(f, "<template id=\"dlc-%u\">\n", k);
            snprintf(msg, sizeof msg, "point %u: double lane change", k);
            if (ms_plot_dlc_svg_stream(f, idp, p.dlc_trace, p.dlc, h->vp, msg, err, errlen))
                bad = 1;
            fputs("</template>\n", f);
        }
    }
    fprintf(f, "<pre id=\"selfcheck\">selfcheck result=pending (the page's script did not run)</pre>\n");
    fputs("<script>\n", f);
    for (const char *const *part = page_js; *part; part++)
        fputs(*part, f);
    fputs("</script>\n</body>\n</html>\n", f);
    store_free(&ps);
    if (bad) {
        ms_atomic_abort(&af);
        if (!err[0])
            snprintf(err, errlen, "%s: write failed (file not created)", path);
        return -1;
    }
    if (ms_atomic_commit(&af)) {
        snprintf(err, errlen, "%s: write failed (file not created)", path);
        return -1;
    }
    return 0;
}
