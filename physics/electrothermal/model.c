/* r2i2 electrothermal — the model: build once, then advance stage by stage.
 *
 * sigma(T) is coupled by re-solving to a tolerance: after every integrator step the
 * element conductances at the new temperatures are compared with the ones the Joule
 * source was computed with, and the current is re-solved when any moved by more than
 * solver.electrothermal.sigma_tolerance (default 1e-3, relative); also at every stage
 * start. Between re-solves the source is frozen (it is not in the Jacobian). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

static const char *fidelity_name(r2i2_fidelity f)
{
  return f == R2I2_FIDELITY_LUMPED ? "lumped" : f == R2I2_FIDELITY_SHEET ? "sheet" : "layered";
}

static int steady_matrix(r2i2_et *et);

static int alloc_arrays(r2i2_et *et)
{
  size_t n = (size_t)et->nnodes, nt = (size_t)et->ntri, nh = (size_t)et->nh, neq = (size_t)et->neq;
  size_t nd = (size_t)et->nd * (size_t)et->levels;
  et->cap = calloc(nd, sizeof(double));
  et->aface = calloc(2 * nd, sizeof(double));
  et->grad = calloc(nd, sizeof(double));
  et->gedge = calloc(nd, sizeof(double));
  et->src = calloc(nd, sizeof(double));
  et->gv = calloc(n * (size_t)et->levels, sizeof(double));
  et->pa = calloc(nd, sizeof(double));
  et->pm = calloc(nd, sizeof(double));
  et->pc = calloc(nd, sizeof(double));
  et->temperature = calloc(n, sizeof(double));
  et->coef.cap = calloc(nt, sizeof(double));
  et->coef.cond = calloc(nt, sizeof(double));
  et->coef.expose = calloc(2 * nt, sizeof(double));
  et->coef.emis = calloc(nt, sizeof(double));
  et->tel = calloc(nt, sizeof(double));
  et->joule = calloc(nt, sizeof(double));
  et->lc = calloc(nh + 1, sizeof(double));
  et->la = calloc(2 * nh + 2, sizeof(double));
  et->lh_rad = calloc(nh + 1, sizeof(double));
  et->y = calloc(neq, sizeof(double));
  et->ys = calloc(neq, sizeof(double));
  et->yp = calloc(neq, sizeof(double));
  et->rwork = calloc(neq, sizeof(double));
  R2I2_CHECK(et->yp && et->rwork && et->pa && et->pm && et->pc && et->gv && et->cap && et->aface && et->grad && et->gedge && et->src && et->temperature && et->coef.cap &&
                 et->coef.cond && et->coef.expose && et->coef.emis && et->tel && et->joule && et->lc && et->la &&
                 et->lh_rad && et->y && et->ys,
             R2I2_MEMORY, "cannot allocate the electrothermal model (%d nodes)", et->nnodes);
  return 0;
}

int r2i2_et_create(const r2i2_case *c, const r2i2_mesh *m, r2i2_log *log, r2i2_et **out)
{
  *out = NULL;
  const r2i2_thermal_settings *ts = &c->solver.thermal;
  R2I2_CHECK(c->layout.nheaters > 0, R2I2_CASE, "the electrothermal physics needs at least one heater");
  r2i2_et *et = calloc(1, sizeof *et);
  R2I2_CHECK(et, R2I2_MEMORY, "cannot allocate the electrothermal model");
  et->c = c;
  et->m = m;
  et->log = log;
  et->fidelity = ts->fidelity;
  et->nnodes = m->nnodes;
  et->ntri = m->ntri;
  et->nh = c->layout.nheaters;
  et->stage = -1;
  et->t_last_sample = -INFINITY;
  const r2i2_material *env = &c->materials[R2I2_CARD_ENVIRONMENT];
  et->t_amb = r2i2_material_value(env, R2I2_ENV_AMBIENT_TEMPERATURE);
  et->h_edge = r2i2_material_value(env, R2I2_ENV_CONVECTION_EDGE);
  et->thickness = 2 * r2i2_material_value(&c->materials[R2I2_CARD_SHEET], R2I2_SHEET_THICKNESS);
  et->t_flow = r2i2_material_value(&c->materials[R2I2_CARD_BOND], R2I2_BOND_FLOW_ONSET);
  const r2i2_property *tl = r2i2_material_prop(&c->materials[R2I2_CARD_SHEET], R2I2_SHEET_MAX_TEMPERATURE);
  et->t_limit = tl ? tl->value : ET_RUNAWAY_TEMPERATURE;
  snprintf(et->t_limit_source, sizeof et->t_limit_source, "%s",
           tl ? tl->source : "no max_temperature on the sheet card: the built-in limit");
  et->ncell = et->fidelity == R2I2_FIDELITY_LAYERED ? ts->layers : 0;
  et->levels = et->fidelity == R2I2_FIDELITY_LAYERED ? 2 * ts->layers + 2 : 1;
  et->h_contact = ET_CONTACT_CONDUCTANCE;
  et->sigma_tol = ts->sigma_tol;
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, ts->order == 1 || et->fidelity == R2I2_FIDELITY_SHEET, R2I2_CASE,
                  "solver.electrothermal.order %d is built for the 'sheet' fidelity only (this case has %s)", ts->order,
                  fidelity_name(et->fidelity));
  R2I2_CALL_GOTO(rc, fail, et_dofs_build(et, ts->order));
  et->neq = (et->fidelity == R2I2_FIDELITY_LUMPED ? et->nh : et->nd * et->levels) + ET_NENERGY;
  et->heaters = calloc((size_t)et->nh, sizeof *et->heaters);
  R2I2_CHECK_GOTO(rc, fail, et->heaters, R2I2_MEMORY, "cannot allocate %d heaters", et->nh);
  R2I2_CALL_GOTO(rc, fail, alloc_arrays(et));
  R2I2_CALL_GOTO(rc, fail, et_geometry_build(m, &et->g));
  for (int h = 0; h < et->nh; ++h)
    R2I2_CALL_GOTO(rc, fail, et_heater_build(et, h));
  R2I2_CALL_GOTO(rc, fail, et_sheet_build(et));
  R2I2_CALL_GOTO(rc, fail, et_convection_setup(et));
  /* the laminate starts at the case's initial_temperature, at the ambient when it has none
   * (every level of `layered`, each heater of `lumped`) */
  double t0 = isfinite(c->initial_temperature) ? c->initial_temperature : et->t_amb;
  for (int i = 0; i < et->neq - ET_NENERGY; ++i)
    et->y[i] = t0;
  if (isfinite(c->initial_temperature))
    r2i2_log_info(log, "electrothermal: initial temperature %.6g K (initial_temperature; ambient %.6g K)", t0,
                  et->t_amb);
  et_temperature_from_state(et, et->y);
  et_sheet_coefficients(et, 0);
  et_lumped_constants(et);
  int layered = et->fidelity == R2I2_FIDELITY_LAYERED;
  /* the energy integrals restart at 0 every stage; their absolute tolerance is the heat a
   * temperature error of atol over the whole laminate stands for, so that they weigh in
   * the error norm alike in every stage */
  double ctot = 0;
  for (int i = 0; i < et->neq - ET_NENERGY; ++i)
    ctot += et->fidelity == R2I2_FIDELITY_LUMPED ? et->lc[i] : et->cap[i];
  et->ctot = ctot > 0 ? ctot : 1.0;
  double atol_e = ts->atol * et->ctot;
  et->tol_now[0] = ts->rtol;
  et->tol_now[1] = ts->atol;
  et->tol_now[2] = ts->max_step;
  if (et->fidelity == R2I2_FIDELITY_SHEET) {
    R2I2_CALL_GOTO(rc, fail, steady_matrix(et));
    R2I2_CALL_GOTO(rc, fail, et_ida_create(et->neq, et->rowptr[et->nd] + ET_NENERGY, et->neq - ET_NENERGY,
                                           ts->rtol, ts->atol, atol_e, ts->max_step, et_res, et_resjac, et, &et->ida));
  } else {
    R2I2_CALL_GOTO(rc, fail, et_cvode_create(et->neq, et_jac_nnz(et), et->neq - ET_NENERGY, ts->rtol, ts->atol,
                                             atol_e, ts->max_step, et_rhs, layered ? NULL : et_jac,
                                             layered ? et_psetup : NULL, layered ? et_psolve : NULL, et, &et->cv));
  }
  r2i2_log_info(log, "electrothermal: fidelity %s, %d unknowns, %d heater(s)", fidelity_name(et->fidelity),
                et->neq - ET_NENERGY, et->nh);
  for (int h = 0; h < et->nh; ++h)
    r2i2_log_info(log, "electrothermal: heater '%s': %d triangles, %.4g squares, R = %.4g ohm at %.2f K",
                  c->layout.heaters[h].name, et->heaters[h].ne, et->heaters[h].r_squares, et->heaters[h].r_unit,
                  et->heaters[h].t_ref);
  *out = et;
  return 0;
fail:
  r2i2_et_destroy(&et);
  return rc;
}

void r2i2_et_destroy(r2i2_et **pet)
{
  if (!pet || !*pet)
    return;
  r2i2_et *et = *pet;
  et_cvode_destroy(&et->cv);
  et_ida_destroy(&et->ida);
  r2i2_la_spd_destroy(&et->mass_spd);
  if (et->heaters)
    for (int h = 0; h < et->nh; ++h)
      et_heater_free(&et->heaters[h]);
  free(et->heaters);
  et_geometry_free(&et->g);
  et_sheet_free(et);
  double *arrays[] = {et->cap, et->aface, et->grad, et->gedge, et->src, et->temperature, et->coef.cap, et->coef.cond,
                      et->coef.expose, et->coef.emis, et->tel, et->joule, et->lc, et->la, et->lh_rad, et->y, et->ys,
                      et->gv, et->pa, et->pm, et->pc, et->yp, et->rwork};
  for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; ++k)
    free(arrays[k]);
  r2i2_la_spd_destroy(&et->steady_spd);
  free(et->steady_map);
  free(et);
  *pet = NULL;
}

void r2i2_et_set_sampler(r2i2_et *et, r2i2_et_sample_fn fn, void *ctx, double interval)
{
  et->sample = fn;
  et->sample_ctx = ctx;
  et->sample_interval = interval;
}

/* The current at the temperatures of state y, scaled to the stage's drives. */
static int update_current(r2i2_et *et, const double *y, int force)
{
  const r2i2_stage *st = &et->c->stages[et->stage];
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    return 0;
  int changed = force;
  for (int h = 0; h < et->nh; ++h) {
    et_heater *H = &et->heaters[h];
    if (st->drive[h].kind == R2I2_DRIVE_OFF && H->voltage == 0 && !force)
      continue;
    et_element_temperatures(et, y, et_heater_level(et, h));
    double change = 0;
    if (!force && H->tcr != 0)
      et_heater_sigma(H, et->tel, &change);
    if (force || change > et->sigma_tol) {
      if (et->npe == 6 && H->tcr != 0)
        et_heater_sigma_p2(H, et, y);
      else
        et_heater_sigma(H, et->tel, NULL);
      R2I2_CALL(et_heater_solve(et, h));
      et->resolves++;
      changed = 1;
    }
    et_heater_drive(H, &st->drive[h]);
  }
  if (changed)
    et_sources(et);
  return 0;
}

int et_current_at(r2i2_et *et, const double *y)
{
  if (et->fidelity == R2I2_FIDELITY_LUMPED || et->stage < 0)
    return 0;
  const r2i2_stage *st = &et->c->stages[et->stage];
  int changed = 0;
  for (int h = 0; h < et->nh; ++h) {
    et_heater *H = &et->heaters[h];
    if (H->tcr == 0 || st->drive[h].kind == R2I2_DRIVE_OFF)
      continue;
    if (et->npe == 6) {
      et_heater_sigma_p2(H, et, y);
    } else {
      et_element_temperatures(et, y, et_heater_level(et, h));
      et_heater_sigma(H, et->tel, NULL);
    }
    R2I2_CALL(et_heater_solve(et, h));
    et->resolves++;
    et_heater_drive(H, &st->drive[h]);
    changed = 1;
  }
  if (changed)
    et_sources(et);
  return 0;
}

/* g[0]: the stage's event (inactive, 1, without one); g[1]: the hottest point against the
 * flow onset, whose crossings are the reported heat-up and cool-down times. */
static int root_fn(double t, const double *y, double *g, void *user)
{
  r2i2_et *et = user;
  double tmax = et_max_temperature(et, y, NULL);
  g[0] = et->threshold > 0 ? tmax - et->threshold : 1.0;
  g[1] = tmax - et->t_flow;
  return 0;
}

/* y'(t0) of the implicit sheet system: C y' = f(y), solved with the consistent capacity. */
static int initial_slope(r2i2_et *et, double t0)
{
  int n = et->nd;
  memset(et->yp, 0, (size_t)et->neq * sizeof *et->yp);
  R2I2_CHECK(et_res(t0, et->y, et->yp, et->rwork, et) == 0, R2I2_NUMERIC,
             "stage '%s': the heat equation cannot be evaluated at its start", et->c->stages[et->stage].name);
  double *val = r2i2_la_spd_values(et->mass_spd);
  for (int p = 0; p < et->steady_nnz; ++p)
    val[p] = et->mval[et->steady_map[p]];
  for (int i = 0; i < et->neq; ++i)
    et->rwork[i] = -et->rwork[i];
  R2I2_CALL(r2i2_la_spd_factor(et->mass_spd, "the heat capacity matrix"));
  R2I2_CALL(r2i2_la_spd_solve(et->mass_spd, et->rwork, et->yp));
  for (int k = 0; k < ET_NENERGY; ++k)
    et->yp[n + k] = et->rwork[n + k];
  return 0;
}

static int check_runaway_lumped(r2i2_et *et)
{
  const r2i2_stage *st = &et->c->stages[et->stage];
  if (et->conv.natural[0] || et->conv.natural[1])
    return 0; /* losses grow as theta^(5/4): a steady state exists at every current */
  for (int h = 0; h < et->nh; ++h) {
    if (st->drive[h].kind != R2I2_DRIVE_CURRENT)
      continue;
    double C, H, R0, al, I = st->drive[h].value;
    r2i2_et_lumped_constants(et, h, &C, &H, &R0, &al);
    double gain = I * I * R0 * al;
    R2I2_CHECK(gain < H, R2I2_NUMERIC,
               "stage '%s': heater '%s' runs away at %.4g A: I^2 R0 alpha = %.4g W/K >= H = %.4g W/K, so its "
               "resistance grows faster than its losses (the threshold current is %.4g A)",
               st->name, et->c->layout.heaters[h].name, I, gain, H, al > 0 ? sqrt(H / (R0 * al)) : INFINITY);
  }
  return 0;
}

/* The stage's integrator settings (its own solver.electrothermal keys, the case's for the
 * rest), given to the integrator when they differ from what it holds. */
static int stage_tolerances(r2i2_et *et, const r2i2_stage *st)
{
  const r2i2_stage_thermal *s = &st->thermal;
  et->sigma_tol = s->sigma_tol;
  if (s->rtol == et->tol_now[0] && s->atol == et->tol_now[1] && s->max_step == et->tol_now[2])
    return 0;
  int nt = et->neq - ET_NENERGY;
  if (et->ida)
    R2I2_CALL(et_ida_tolerances(et->ida, nt, s->rtol, s->atol, s->atol * et->ctot, s->max_step));
  else if (et->cv)
    R2I2_CALL(et_cvode_tolerances(et->cv, nt, s->rtol, s->atol, s->atol * et->ctot, s->max_step));
  et->tol_now[0] = s->rtol;
  et->tol_now[1] = s->atol;
  et->tol_now[2] = s->max_step;
  r2i2_log_info(et->log, "electrothermal: stage '%s': rtol %.3g, atol %.3g K, max_step %.3g s", st->name, s->rtol,
                s->atol, s->max_step);
  return 0;
}

static int begin_stage(r2i2_et *et, int stage, double t0, double t1)
{
  const r2i2_stage *st = &et->c->stages[stage];
  if (et->stage >= 0)
    et->stored_prev += et_stored(et, et->y) - et->stored_stage0;
  et->stage = stage;
  R2I2_CALL(stage_tolerances(et, st));
  et_sheet_coefficients(et, stage);
  et_lumped_constants(et);
  et->stored_stage0 = et_stored(et, et->y);
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    R2I2_CALL(check_runaway_lumped(et));
  R2I2_CALL(update_current(et, et->y, 1));
  et->threshold = 0;
  et->event_rising = 0;
  if (st->until == R2I2_UNTIL_HOT || st->until == R2I2_UNTIL_COOLED) {
    et->threshold = st->until_temperature;
    et->event_rising = st->until == R2I2_UNTIL_HOT;
  } else if (st->until == R2I2_UNTIL_SET && !et->defer_set) {
    et->threshold = et->t_flow;
  }
  et->event_fired = 0;
  et->t = t0;
  et->t_sample = t0;
  et->cross_up = et->cross_down = NAN;
  long now[3];
  et_integrator_stage_stats(et, &now[0], &now[1], &now[2]);
  for (int k = 0; k < 3; ++k)
    et->stat_prev[k] += now[k];
  et->resolves_stage0 = et->resolves;
  int n = et->neq - ET_NENERGY;
  for (int k = 0; k < ET_NENERGY; ++k) {
    et->energy_prev[k] += et->y[n + k];
    et->y[n + k] = 0;
  }
  if (et->ida) {
    R2I2_CALL(initial_slope(et, t0));
    return et_ida_restart(et->ida, t0, et->y, et->yp, t1, root_fn, ET_NROOTS);
  }
  return et_cvode_restart(et->cv, t0, et->y, t1, root_fn, ET_NROOTS);
}

void r2i2_et_defer_set_event(r2i2_et *et, int defer) { et->defer_set = defer; }

static int emit(r2i2_et *et, double t, const double *y)
{
  if (!et->sample || t <= et->t_last_sample)
    return 0;
  memcpy(et->ys, y, (size_t)et->neq * sizeof *y);
  et_temperature_from_state(et, et->ys);
  et->t_last_sample = t;
  return et->sample(et->sample_ctx, et->stage, t, et->temperature);
}

static int check_health(r2i2_et *et, const double *y, double t)
{
  int at = 0;
  double tmax = -INFINITY;
  for (int i = 0; i < et->neq - ET_NENERGY; ++i)
    if (!(y[i] <= tmax)) {
      tmax = y[i];
      at = i;
      if (isnan(tmax))
        break;
    }
  if (et->fidelity != R2I2_FIDELITY_LUMPED)
    at /= et->levels;
  if (tmax < et->t_limit)
    return 0;
  const r2i2_stage *st = &et->c->stages[et->stage];
  char where[160];
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    snprintf(where, sizeof where, "heater '%s'", et->c->layout.heaters[at].name);
  else if (at < et->nnodes)
    snprintf(where, sizeof where, "node %d at (%.3f, %.3f) mm", at, 1e3 * et->m->xy[2 * at],
             1e3 * et->m->xy[2 * at + 1]);
  else { /* a P2 edge dof: the middle of its edge */
    const int *e = &et->edge_v[2 * (at - et->nnodes)];
    const double *p = et->m->xy;
    snprintf(where, sizeof where, "the middle of edge (%d, %d) at (%.3f, %.3f) mm", e[0], e[1],
             0.5e3 * (p[2 * e[0]] + p[2 * e[1]]), 0.5e3 * (p[2 * e[0] + 1] + p[2 * e[1] + 1]));
  }
  R2I2_CHECK(!isnan(tmax), R2I2_NUMERIC, "stage '%s': the temperature of %s is not a number at t = %.6g s: the "
             "integration diverged", st->name, where, t);
  /* what drives it there: a current drive with a positive tcr can run away */
  int current_tcr = 0;
  for (int h = 0; h < et->nh; ++h)
    current_tcr |= st->drive[h].kind == R2I2_DRIVE_CURRENT && et->heaters[h].tcr > 0;
  R2I2_FAIL(R2I2_NUMERIC,
            "stage '%s': %s reached %.6g K at t = %.6g s, above the sheet's max_temperature %.6g K (%s); the laminate "
            "does not survive this drive%s. Lower the drive, or raise materials.overrides.sheet.max_temperature to go on",
            st->name, where, tmax, t, et->t_limit, et->t_limit_source,
            current_tcr ? " (a current drive with a positive tcr runs away when I^2 R0 alpha exceeds the heater's losses)"
                        : "");
}

static int advance_steady(r2i2_et *et, int stage, double t0, double t1, double *t_end);

int r2i2_et_advance(r2i2_et *et, int stage, double t0, double t1, double *t_end)
{
  *t_end = t1;
  R2I2_CHECK(stage >= 0 && stage < et->c->nstages && t1 >= t0, R2I2_USAGE, "bad stage %d or interval [%g, %g]",
             stage, t0, t1);
  if (et->c->stages[stage].until == R2I2_UNTIL_STEADY)
    return advance_steady(et, stage, t0, t1, t_end);
  if (stage != et->stage || fabs(t0 - et->t) > 1e-12 * fmax(1.0, fabs(t0))) {
    R2I2_CALL(begin_stage(et, stage, t0, t1));
    R2I2_CALL(emit(et, t0, et->y));
    double tmax = et_max_temperature(et, et->y, NULL);
    if (et->threshold > 0 && (et->event_rising ? tmax >= et->threshold : tmax < et->threshold)) {
      et->event_fired = 1;
      *t_end = t0;
      return 0;
    }
  } else {
    R2I2_CALL(et->ida ? et_ida_stop_time(et->ida, t1) : et_cvode_stop_time(et->cv, t1));
  }
  double interval = et->sample_interval > 0 ? et->sample_interval : et->c->stages[stage].duration / 200.0;
  double t = t0;
  while (t < t1) {
    int roots[ET_NROOTS];
    R2I2_CALL(et->ida ? et_ida_step(et->ida, t1, &t, roots) : et_cvode_step(et->cv, t1, &t, roots));
    const double *y = et->ida ? et_ida_state(et->ida) : et_cvode_state(et->cv);
    R2I2_CALL(check_health(et, y, t));
    while (et->t_sample + interval < t - 1e-12 * interval) {
      et->t_sample += interval;
      R2I2_CALL(et->ida ? et_ida_state_at(et->ida, et->t_sample, et->ys)
                        : et_cvode_state_at(et->cv, et->t_sample, et->ys));
      R2I2_CALL(emit(et, et->t_sample, et->ys));
    }
    memcpy(et->y, y, (size_t)et->neq * sizeof *y);
    if (roots[1] > 0 && isnan(et->cross_up))
      et->cross_up = t;
    if (roots[1] < 0 && isnan(et->cross_down))
      et->cross_down = t;
    if (roots[0]) {
      et->event_fired = 1;
      break;
    }
    /* sheet: the residual holds the exact source; this sets it (and the heaters' R, V,
     * I) at the accepted state for the outputs. The others re-solve to sigma_tolerance. */
    R2I2_CALL(et->ida ? et_current_at(et, et->y) : update_current(et, et->y, 0));
  }
  et->t = t;
  *t_end = t;
  et_temperature_from_state(et, et->y);
  R2I2_CALL(emit(et, t, et->y));
  et_temperature_from_state(et, et->y);
  return 0;
}

/* The upper-triangle pattern of the node adjacency, for the steady Newton matrix and the
 * consistent capacity (both SPD, both CHOLMOD, one analysis each per mesh). */
static int steady_matrix(r2i2_et *et)
{
  int n = et->nd, nnz = 0;
  int *colptr = calloc((size_t)n + 1, sizeof *colptr);
  int *rowind = malloc((size_t)et->rowptr[n] * sizeof *rowind);
  et->steady_map = malloc((size_t)et->rowptr[n] * sizeof *et->steady_map);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, colptr && rowind && et->steady_map, R2I2_MEMORY, "cannot allocate the steady solver");
  /* the matrices are symmetric: column j of the upper triangle is row j up to j */
  for (int j = 0; j < n; ++j) {
    for (int k = et->rowptr[j]; k < et->rowptr[j + 1]; ++k)
      if (et->colind[k] <= j) {
        rowind[nnz] = et->colind[k];
        et->steady_map[nnz++] = k;
      }
    colptr[j + 1] = nnz;
  }
  et->steady_nnz = nnz;
  R2I2_CALL_GOTO(rc, done, r2i2_la_spd_create(n, colptr, rowind, R2I2_LA_SPD_SIMPLICIAL, &et->steady_spd));
  rc = r2i2_la_spd_create(n, colptr, rowind, R2I2_LA_SPD_SIMPLICIAL, &et->mass_spd);
done:
  free(colptr);
  free(rowind);
  return rc;
}

/* Newton on the steady sheet equations f(T) = 0 (the residual of the transient model with
 * T' = 0, so the same consistent matrices and the exact sigma(T) source): the matrix is
 * the Jacobian with the face-loss derivatives averaged over each pair of nodes and the
 * Joule slope of a uniformly warming heater (joule_slope in heat.c), SPD for CHOLMOD;
 * the residual is exact, so the iteration converges to the discrete steady state. */
static int steady_solve(r2i2_et *et, int stage, double t0)
{
  R2I2_CHECK(et->fidelity == R2I2_FIDELITY_SHEET, R2I2_CASE,
             "stage '%s': the steady state (until: steady) is solved for the 'sheet' fidelity only (this case has %s)",
             et->c->stages[stage].name, fidelity_name(et->fidelity));
  R2I2_CALL(begin_stage(et, stage, t0, t0 + 1.0));
  int n = et->nd, nnz = et->steady_nnz, rc = 0;
  double *dT = et->ys, ta = et->t_amb, step = INFINITY;
  memset(et->yp, 0, (size_t)et->neq * sizeof *et->yp);
  int it = 0, nfac = 0;
  for (; it < 200 && !(step < 1e-10 * ta); ++it) {
    R2I2_CHECK(et_res(0.0, et->y, et->yp, et->rwork, et) == 0, R2I2_NUMERIC,
               "stage '%s': the steady heat equations cannot be evaluated", et->c->stages[stage].name);
    for (int k = 0; k < n; ++k)
      et->rwork[k] = -et->rwork[k];
    et_sheet_jacobian(et, 0.0, et->y, 1);
    /* the values are the factor's: with constant faces and no Joule slope (a fixed-power or
     * tcr-0 drive) the matrix does not change between iterations, and its factor is kept */
    double *val = r2i2_la_spd_values(et->steady_spd);
    int changed = !et->steady_factored;
    for (int p = 0; p < nnz; ++p) {
      double v = et->jval[et->steady_map[p]];
      changed |= val[p] != v;
      val[p] = v;
    }
    if (changed) {
      et->steady_factored = 0;
      R2I2_CALL(r2i2_la_spd_factor(et->steady_spd, "the steady heat equations (a drive beyond runaway makes them indefinite)"));
      et->steady_factored = 1;
      ++nfac;
    }
    R2I2_CALL(r2i2_la_spd_solve(et->steady_spd, et->rwork, dT));
    step = 0;
    for (int k = 0; k < n; ++k) {
      et->y[k] += dT[k];
      step = fmax(step, fabs(dT[k]));
    }
    R2I2_CHECK(isfinite(step), R2I2_NUMERIC, "stage '%s': the steady heat solve diverged", et->c->stages[stage].name);
  }
  R2I2_CALL(check_health(et, et->y, t0)); /* the steady state itself, not the Newton iterates */
  R2I2_CHECK(step < 1e-10 * ta, R2I2_NUMERIC,
             "stage '%s': the steady heat solve did not converge in %d Newton iterations (last step %.3g K)",
             et->c->stages[stage].name, it, step);
  R2I2_CALL(et_current_at(et, et->y));
  et->steady_iterations += it;
  et_temperature_from_state(et, et->y);
  /* the jump to the steady state is not integrated: the energy account restarts from it,
   * and while the stage holds it the energies grow at the steady rates */
  et->stored_stage0 = et_stored(et, et->y);
  R2I2_CHECK(et_res(t0, et->y, et->yp, et->rwork, et) == 0, R2I2_NUMERIC, "stage '%s': the steady state cannot be "
             "evaluated", et->c->stages[stage].name);
  for (int k = 0; k < ET_NENERGY; ++k)
    et->steady_rate[k] = -et->rwork[n + k];
  r2i2_log_info(et->log, "electrothermal: stage '%s': steady state in %d Newton iterations, %d factorisations (last "
                "step %.2e K)", et->c->stages[stage].name, it, nfac, step);
  return rc;
}

int r2i2_et_steady(r2i2_et *et, int stage)
{
  R2I2_CHECK(stage >= 0 && stage < et->c->nstages, R2I2_USAGE, "no stage %d", stage);
  R2I2_CALL(steady_solve(et, stage, 0.0));
  et->stage = -1; /* the next advance restarts from this state */
  return 0;
}

/* until: steady: the steady state at the stage start, held over [t0, t1] (samples at the
 * interval, the energy integrals growing at the steady rates). */
static int advance_steady(r2i2_et *et, int stage, double t0, double t1, double *t_end)
{
  if (stage != et->stage || fabs(t0 - et->t) > 1e-12 * fmax(1.0, fabs(t0))) {
    R2I2_CALL(steady_solve(et, stage, t0));
    R2I2_CALL(emit(et, t0, et->y));
  }
  int n = et->neq - ET_NENERGY;
  double interval = et->sample_interval > 0 ? et->sample_interval : et->c->stages[stage].duration / 200.0;
  memcpy(et->ys, et->y, (size_t)et->neq * sizeof *et->ys);
  while (et->t_sample + interval < t1 - 1e-12 * interval) {
    et->t_sample += interval;
    for (int k = 0; k < ET_NENERGY; ++k)
      et->ys[n + k] = et->y[n + k] + et->steady_rate[k] * (et->t_sample - t0);
    R2I2_CALL(emit(et, et->t_sample, et->ys));
  }
  for (int k = 0; k < ET_NENERGY; ++k)
    et->y[n + k] += et->steady_rate[k] * (t1 - t0);
  et->t = t1;
  *t_end = t1;
  et_temperature_from_state(et, et->y);
  R2I2_CALL(emit(et, t1, et->y));
  et_temperature_from_state(et, et->y);
  return 0;
}

int r2i2_et_nnodes(const r2i2_et *et) { return et->nnodes; }
const double *r2i2_et_temperature(const r2i2_et *et) { return et->temperature; }
const double *r2i2_et_joule(const r2i2_et *et) { return et->joule; }

double r2i2_et_face_temperature(const r2i2_et *et, int node, int face)
{
  if (et->fidelity != R2I2_FIDELITY_LAYERED)
    return et->temperature[node];
  return et->y[node * et->levels + (face ? et->levels - 1 : 0)];
}

int r2i2_et_heater_state(const r2i2_et *et, int h, r2i2_et_heater *o)
{
  R2I2_CHECK(h >= 0 && h < et->nh, R2I2_USAGE, "no heater %d", h);
  const et_heater *H = &et->heaters[h];
  memset(o, 0, sizeof *o);
  if (et->fidelity == R2I2_FIDELITY_LUMPED) {
    double C, Hl, R0, al;
    r2i2_et_lumped_constants(et, h, &C, &Hl, &R0, &al);
    double R = R0 * (1 + al * (et->y[h] - et->t_amb));
    const r2i2_drive *d = et->stage >= 0 ? &et->c->stages[et->stage].drive[h] : NULL;
    double P = 0;
    if (d)
      P = d->kind == R2I2_DRIVE_POWER     ? d->value
          : d->kind == R2I2_DRIVE_VOLTAGE ? d->value * d->value / R
          : d->kind == R2I2_DRIVE_CURRENT ? d->value * d->value * R
                                          : 0;
    o->resistance = R;
    o->power = o->joule_integral = P;
    o->voltage = sqrt(P * R);
    o->current = o->voltage / R;
    return 0;
  }
  o->resistance = H->r_unit;
  o->voltage = H->voltage;
  o->current = H->current;
  o->power = H->voltage * H->current;
  o->joule_integral = H->voltage * H->voltage * H->joule_unit;
  return 0;
}

void r2i2_et_energy_get(const r2i2_et *et, r2i2_et_energy *e)
{
  const double *y = et->t_last_sample > et->t ? et->ys : et->y;
  int n = et->neq - ET_NENERGY;
  e->input = et->energy_prev[0] + y[n];
  e->convection = et->energy_prev[1] + y[n + 1];
  e->radiation = et->energy_prev[2] + y[n + 2];
  e->edge = et->energy_prev[3] + y[n + 3];
  e->stored = et->stored_prev + (et->stage >= 0 ? et_stored(et, y) - et->stored_stage0 : et_stored(et, y));
}

void r2i2_et_stats(const r2i2_et *et, long *steps, long *jac_evals, long *current_solves)
{
  long nf;
  et_integrator_stats(et, steps, &nf, jac_evals);
  *current_solves = et->resolves;
}

void et_integrator_stage_stats(const r2i2_et *et, long *steps, long *res_evals, long *jac_evals)
{
  if (et->ida)
    et_ida_stats(et->ida, steps, res_evals, jac_evals);
  else
    et_cvode_stats(et->cv, steps, res_evals, jac_evals);
}

void et_integrator_stats(const r2i2_et *et, long *steps, long *res_evals, long *jac_evals)
{
  et_integrator_stage_stats(et, steps, res_evals, jac_evals);
  *steps += et->stat_prev[0];
  *res_evals += et->stat_prev[1];
  *jac_evals += et->stat_prev[2];
}

void r2i2_et_stage_stats(const r2i2_et *et, long *steps, long *current_solves)
{
  long nr, nj;
  et_integrator_stage_stats(et, steps, &nr, &nj);
  *current_solves = et->resolves - et->resolves_stage0;
}

void r2i2_et_crossings(const r2i2_et *et, double *up, double *down)
{
  *up = et->cross_up;
  *down = et->cross_down;
}
