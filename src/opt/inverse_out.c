/* `r2i2 inverse`: the outputs. Each target's search writes its result and history to
 * targets/NAME.csv (in its own process); the driver reads them back and writes
 * designs.csv and stdout, history.png, a runnable case per design (designs/NAME/) and
 * the designs' heaters united in pattern.svg. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "opt/inverse_private.h"
#include "plot/plot.h"

int r2i2_inverse_write_target(const inv_ctx *ic, int t, const r2i2_opt_result *res)
{
  const inv_spec *sp = ic->spec;
  char path[1500];
  snprintf(path, sizeof path, "%s/targets/%s.csv", ic->out, sp->targets[t].name);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  /* first line: the result; then the history */
  fprintf(f, "result,%d,%d,%d,%s,%.17g,%.17g", res->evaluations, res->cache_hits, res->accepted,
          r2i2_opt_stop_name(res->stop), res->best_f, res->best_response);
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(f, ",%.17g", res->best_x[k]);
  fputc('\n', f);
  for (int r = 0; r < res->nrecords; ++r) {
    const r2i2_opt_record *rec = &res->records[r];
    fprintf(f, "%d,%d,%d", rec->hop, rec->evaluation, rec->cached);
    for (int k = 0; k < sp->nfree; ++k)
      fprintf(f, ",%.17g", rec->x[k]);
    if (isfinite(rec->response))
      fprintf(f, ",%.17g,%.17g\n", rec->response, rec->f);
    else
      fprintf(f, ",nan,%.17g\n", rec->f);
  }
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  return 0;
}

int r2i2_inverse_read_target(const inv_ctx *ic, int t, inv_outcome *oc, FILE *history)
{
  const inv_spec *sp = ic->spec;
  char path[1500], line[4096];
  snprintf(path, sizeof path, "%s/targets/%s.csv", ic->out, sp->targets[t].name);
  FILE *f = fopen(path, "r");
  R2I2_CHECK(f, R2I2_INTERNAL, "target '%s' wrote no result ('%s')", sp->targets[t].name, path);
  int rc = 0, cap = 0;
  memset(oc, 0, sizeof *oc);
  oc->angle = NAN;
  int ok = fgets(line, sizeof line, f) != NULL;
  char *p = line + 7, *end;
  ok = ok && !strncmp(line, "result,", 7);
  if (ok) {
    oc->evaluations = (int)strtol(p, &end, 10);
    oc->hits = (int)strtol(end + 1, &end, 10);
    oc->accepted = (int)strtol(end + 1, &end, 10);
    p = end + 1;
    size_t n = strcspn(p, ",");
    snprintf(oc->stop, sizeof oc->stop, "%.*s", (int)(n < 15 ? n : 15), p);
    oc->f = strtod(p + n + 1, &end);
    oc->angle = strtod(end + 1, &end);
    for (int k = 0; k < sp->nfree; ++k)
      oc->x[k] = strtod(end + 1, &end);
  }
  R2I2_CHECK_GOTO(rc, done, ok, R2I2_INTERNAL, "'%s': not a target result", path);
  while (fgets(line, sizeof line, f)) {
    if (oc->nrec == cap) {
      cap = cap ? 2 * cap : 64;
      double *a = realloc(oc->call, (size_t)cap * sizeof *a), *b = a ? realloc(oc->resp, (size_t)cap * sizeof *b) : NULL;
      if (a)
        oc->call = a;
      if (b)
        oc->resp = b;
      R2I2_CHECK_GOTO(rc, done, a && b, R2I2_MEMORY, "cannot read the history");
    }
    /* hop,evaluation,cached,x...,response,f */
    char *q = line;
    double vals[R2I2_OPT_MAX_VARS + 5];
    int nv = 0;
    while (nv < sp->nfree + 5) {
      vals[nv++] = strncmp(q, "nan", 3) == 0 ? NAN : strtod(q, &end);
      if (strncmp(q, "nan", 3) == 0)
        end = q + 3;
      if (*end != ',')
        break;
      q = end + 1;
    }
    oc->call[oc->nrec] = oc->nrec + 1;
    oc->resp[oc->nrec] = vals[3 + sp->nfree];
    oc->nrec++;
    fprintf(history, "%s,%d,%d,%d,%d", sp->targets[t].name, oc->nrec, (int)vals[0], (int)vals[1], (int)vals[2]);
    for (int k = 0; k < sp->nfree; ++k) {
      const inv_var *v = &sp->vars[sp->free_var[k]];
      fprintf(history, ",%.10g", (vals[3 + k] - v->unit_offset) / v->unit_scale);
    }
    fprintf(history, !isfinite(vals[3 + sp->nfree]) ? ",,%.6g\n" : sp->objective == INV_OBJ_SURFACE ? ",%.6g,%.6g\n" : ",%.6f,%.6g\n",
            isfinite(vals[3 + sp->nfree]) ? vals[3 + sp->nfree] : vals[4 + sp->nfree], vals[4 + sp->nfree]);
  }
done:
  fclose(f);
  return rc;
}

static void ring_path(FILE *f, const r2i2_ring *r)
{
  for (int i = 0; i < r->n; ++i)
    fprintf(f, "%s%.4f %.4f", i ? " L " : "M ", r->pts[i].x * 1e3 + 0.0, -r->pts[i].y * 1e3 + 0.0);
  fprintf(f, " Z");
}

int r2i2_inverse_write_svg(const char *path, const r2i2_region *r, const char *id, double margin)
{
  double lo[2], hi[2];
  r2i2_region_bbox(r, lo, hi);
  R2I2_CHECK(r->n > 0 && hi[0] > lo[0] && hi[1] > lo[1], R2I2_GEOMETRY, "the heater pattern for '%s' is empty", path);
  double x0 = (lo[0] - margin) * 1e3, y0 = (-hi[1] - margin) * 1e3;
  double w = (hi[0] - lo[0] + 2 * margin) * 1e3, h = (hi[1] - lo[1] + 2 * margin) * 1e3;
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<!-- r2i2 inverse: the designed heater pattern, to cut from the conductive fabric. mm, y up in the\n"
             "     actuator is y down here. Hairline red strokes (0.01 mm) for a vector cut. -->\n"
             "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.4fmm\" height=\"%.4fmm\" "
             "viewBox=\"%.4f %.4f %.4f %.4f\">\n",
          w, h, x0, y0, w, h);
  fprintf(f, "  <g id=\"%s\" fill=\"none\" stroke=\"#ff0000\" stroke-width=\"0.01\">\n", id);
  for (int p = 0; p < r->n; ++p) {
    fprintf(f, "    <path id=\"%s-%d\" d=\"", id, p + 1);
    ring_path(f, &r->polys[p].outer);
    for (int hl = 0; hl < r->polys[p].nholes; ++hl) {
      fputc(' ', f);
      ring_path(f, &r->polys[p].holes[hl]);
    }
    fprintf(f, "\"/>\n");
  }
  fprintf(f, "  </g>\n</svg>\n");
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  return 0;
}

/* CASE/inverse.partial/designs/NAME/case.yaml: the case as written with the design's
 * overrides, without its inverse section. */
static int write_design_case(const inv_ctx *ic, const char *name, const double *xf)
{
  char path[1500];
  snprintf(path, sizeof path, "%s/case.yaml", ic->case_dir);
  r2i2_tree *tree = NULL;
  int rc = 0;
  R2I2_CALL(r2i2_tree_load(path, &tree));
  inv_sets s;
  r2i2_inverse_design_sets(ic, xf, &s);
  for (int i = 0; i < s.n; ++i)
    R2I2_CALL_GOTO(rc, done, r2i2_tree_set(tree, s.sets[i]));
  snprintf(path, sizeof path, "%s/designs", ic->out);
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_mkdir(path));
  snprintf(path, sizeof path, "%s/designs/%s", ic->out, name);
  R2I2_CALL_GOTO(rc, done, r2i2_inverse_mkdir(path));
  snprintf(path, sizeof path, "%s/designs/%s/case.yaml", ic->out, name);
  r2i2_node *root = r2i2_tree_root(tree);
  /* hide the inverse section from the emitter: move it last and shorten the map */
  int k = -1;
  for (int i = 0; i < root->n; ++i)
    if (!strcmp(root->keys[i], "inverse"))
      k = i;
  if (k >= 0) {
    char *key = root->keys[k];
    r2i2_node *item = root->items[k];
    int line = root->key_lines[k];
    for (int i = k; i + 1 < root->n; ++i) {
      root->keys[i] = root->keys[i + 1];
      root->items[i] = root->items[i + 1];
      root->key_lines[i] = root->key_lines[i + 1];
    }
    root->keys[root->n - 1] = key;
    root->items[root->n - 1] = item;
    root->key_lines[root->n - 1] = line;
    root->n--;
  }
  FILE *f = fopen(path, "w");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(f, "# Written by `r2i2 inverse %s`: design '%s' (run it with `r2i2 run` on this folder).\n", ic->case_dir,
          name);
  rc = r2i2_tree_emit(tree, f);
  if (fclose(f) != 0 && rc == 0)
    rc = r2i2_error_set(R2I2_IO, __FILE__, __LINE__, __func__, "cannot write '%s'", path);
  if (k >= 0)
    root->n++;
done:
  r2i2_tree_destroy(&tree);
  return rc;
}

/* The heaters of design xf (every heater of the case with the design applied). */
static int design_heaters(const inv_ctx *ic, const double *xf, r2i2_region *out)
{
  inv_sets s;
  r2i2_inverse_design_sets(ic, xf, &s);
  r2i2_case *c = NULL;
  int rc = 0;
  R2I2_CALL(r2i2_case_load(ic->case_dir, s.n, s.sets, NULL, &c));
  r2i2_region acc = {0, NULL};
  for (int h = 0; h < c->layout.nheaters; ++h) {
    r2i2_region u = {0, NULL};
    R2I2_CALL_GOTO(rc, done, r2i2_region_union(&acc, &c->layout.heaters[h].shape, &u));
    r2i2_region_free(&acc);
    acc = u;
  }
  *out = acc;
  acc.n = 0;
  acc.polys = NULL;
done:
  r2i2_region_free(&acc);
  r2i2_case_destroy(&c);
  return rc;
}

/* designs.csv and the table on stdout: a row per target. */
static int write_designs(const inv_ctx *ic, const inv_outcome *oc, double wall)
{
  const inv_spec *sp = ic->spec;
  char path[1500];
  /* designs.csv and stdout */
  snprintf(path, sizeof path, "%s/designs.csv", ic->out);
  FILE *f = fopen(path, "w");
  R2I2_CHECK(f, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  int surf = sp->objective == INV_OBJ_SURFACE;
  fprintf(f, surf ? "target" : "target,target_angle [deg]");
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(f, *sp->vars[sp->free_var[k]].unit ? ",%s [%s]" : ",%s", sp->vars[sp->free_var[k]].name,
            sp->vars[sp->free_var[k]].unit);
  fprintf(f, surf ? ",%s [deg^2],rms_normal_angle [deg]" : ",%s [deg],error [deg]", sp->measure);
  fprintf(f, ",within_tolerance,designs_evaluated,cache_hits,accepted_hops,stop\n");
  printf("%-12s %10s", "target", surf ? "" : "angle*");
  for (int k = 0; k < sp->nfree; ++k)
    printf(" %14s", sp->vars[sp->free_var[k]].name);
  printf(" %10s %9s  %s\n", surf ? "misfit" : "reached", surf ? "RMS" : "error", "designs (hits), stop");
  for (int t = 0; t < sp->ntargets; ++t) {
    /* surface: the RMS normal angle sqrt(E) is the error, compared with the tolerance */
    double err = surf ? sqrt(oc[t].angle) : oc[t].angle - sp->targets[t].angle;
    if (surf) {
      fprintf(f, "%s", sp->targets[t].name);
      printf("%-12s %10s", sp->targets[t].name, "");
    } else {
      fprintf(f, "%s,%.6g", sp->targets[t].name, sp->targets[t].angle);
      printf("%-12s %8.2f d", sp->targets[t].name, sp->targets[t].angle);
    }
    for (int k = 0; k < sp->nfree; ++k) {
      const inv_var *v = &sp->vars[sp->free_var[k]];
      double u = (oc[t].x[k] - v->unit_offset) / v->unit_scale;
      fprintf(f, ",%.10g", u);
      printf(" %11.4g %-2s", u, v->unit);
    }
    int within = isfinite(err) && fabs(err) <= sp->tolerance;
    if (isfinite(err))
      fprintf(f, ",%.6f,%.6f", oc[t].angle, err);
    else
      fprintf(f, ",,");
    fprintf(f, ",%d,%d,%d,%d,%s\n", within, oc[t].evaluations, oc[t].hits, oc[t].accepted, oc[t].stop);
    printf(surf ? " %8.4g d2 %8.4g d  %d (%d), %s%s\n" : " %8.2f d %+8.2f d  %d (%d), %s%s\n", oc[t].angle, err, oc[t].evaluations, oc[t].hits, oc[t].stop,
           within ? "" : "  NOT within tolerance");
  }
  R2I2_CHECK(fclose(f) == 0, R2I2_IO, "cannot write '%s'", path);
  printf("wall time %.1f s\n", wall);
  return 0;
}

/* history.png: the measured response of every call, one series per target, and the
 * targets (the records without a response are dropped from oc). */
static int plot_history(const inv_ctx *ic, inv_outcome *oc)
{
  const inv_spec *sp = ic->spec;
  int surf = sp->objective == INV_OBJ_SURFACE;
  char path[1500];
  r2i2_series ser[2 * INV_MAX_TARGETS];
  double tx[INV_MAX_TARGETS][2], ty[INV_MAX_TARGETS][2];
  char labels[2 * INV_MAX_TARGETS][96];
  int ns = 0;
  for (int t = 0; t < sp->ntargets; ++t) {
    int m = 0;
    for (int r = 0; r < oc[t].nrec; ++r)
      if (isfinite(oc[t].resp[r])) {
        oc[t].call[m] = oc[t].call[r];
        oc[t].resp[m++] = oc[t].resp[r];
      }
    if (m == 0)
      continue;
    snprintf(labels[ns], sizeof labels[ns], "%s", sp->targets[t].name);
    ser[ns] = (r2i2_series){m, oc[t].call, oc[t].resp, labels[ns], 1};
    ns++;
    tx[t][0] = 1;
    tx[t][1] = oc[t].call[m - 1] > 1 ? oc[t].call[m - 1] : 2;
    ty[t][0] = ty[t][1] = surf ? 0 : sp->targets[t].angle;
    snprintf(labels[ns], sizeof labels[ns], "%s target", sp->targets[t].name);
    ser[ns] = (r2i2_series){2, tx[t], ty[t], labels[ns], 0};
    ns++;
  }
  if (ns > 0) {
    char yl[200];
    snprintf(path, sizeof path, "%s/history.png", ic->out);
    snprintf(yl, sizeof yl, "%s [%s]", sp->measure, surf ? "deg^2" : "deg");
    r2i2_plot_opts po = {"r2i2 inverse: every design the search asked for", "call [-]", yl, 0, 0, 0, 0, 0};
    R2I2_CALL(r2i2_plot_lines(path, &po, ns, ser));
  }
  return 0;
}

/* A runnable case per design (designs/NAME/) and the designs' heaters united in
 * pattern.svg. */
static int write_patterns(const inv_ctx *ic, const inv_outcome *oc)
{
  const inv_spec *sp = ic->spec;
  char path[1500];
  int rc = 0;
  r2i2_region all = {0, NULL};
  for (int t = 0; t < sp->ntargets && rc == 0; ++t) {
    if (!isfinite(oc[t].angle))
      continue;
    r2i2_region h = {0, NULL}, u = {0, NULL};
    R2I2_CALL_GOTO(rc, done, write_design_case(ic, sp->targets[t].name, oc[t].x));
    R2I2_CALL_GOTO(rc, done, design_heaters(ic, oc[t].x, &h));
    rc = r2i2_region_union(&all, &h, &u);
    r2i2_region_free(&h);
    R2I2_CALL_GOTO(rc, done, rc);
    r2i2_region_free(&all);
    all = u;
  }
  if (all.n > 0) {
    snprintf(path, sizeof path, "%s/pattern.svg", ic->out);
    R2I2_CALL_GOTO(rc, done, r2i2_inverse_write_svg(path, &all, "heater", 5e-3));
  }
done:
  r2i2_region_free(&all);
  return rc;
}

int r2i2_inverse_write_outputs(const inv_ctx *ic, inv_outcome *oc, double wall)
{
  R2I2_CALL(write_designs(ic, oc, wall));
  R2I2_CALL(plot_history(ic, oc));
  return write_patterns(ic, oc);
}

void r2i2_inverse_history_header(const inv_spec *sp, FILE *hist)
{
  fprintf(hist, "target,call,hop,design,cached");
  for (int k = 0; k < sp->nfree; ++k)
    fprintf(hist, *sp->vars[sp->free_var[k]].unit ? ",%s [%s]" : ",%s", sp->vars[sp->free_var[k]].name,
            sp->vars[sp->free_var[k]].unit);
  fprintf(hist, sp->objective == INV_OBJ_SURFACE ? ",%s [deg^2],objective [deg^2]\n" : ",%s [deg],objective [deg^2]\n",
          sp->measure);
}
