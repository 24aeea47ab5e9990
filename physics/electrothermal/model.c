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

static int alloc_arrays(r2i2_et *et)
{
  size_t n = (size_t)et->nnodes, nt = (size_t)et->ntri, nh = (size_t)et->nh, neq = (size_t)et->neq;
  size_t nd = n * (size_t)et->levels;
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
  R2I2_CHECK(et->pa && et->pm && et->pc && et->gv && et->cap && et->aface && et->grad && et->gedge && et->src && et->temperature && et->coef.cap &&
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
  et->t_amb = r2i2_material_value(env, "ambient_temperature");
  et->h_edge = r2i2_material_value(env, "convection_edge");
  et->thickness = 2 * r2i2_material_value(&c->materials[R2I2_CARD_SHEET], "thickness");
  et->t_flow = r2i2_material_value(&c->materials[R2I2_CARD_BOND], "flow_onset");
  et->ncell = et->fidelity == R2I2_FIDELITY_LAYERED ? ts->layers : 0;
  et->levels = et->fidelity == R2I2_FIDELITY_LAYERED ? 2 * ts->layers + 2 : 1;
  et->h_contact = ET_CONTACT_CONDUCTANCE;
  et->sigma_tol = ts->sigma_tol;
  et->neq = (et->fidelity == R2I2_FIDELITY_LUMPED ? et->nh : et->nnodes * et->levels) + ET_NENERGY;
  int rc = 0;
  et->heaters = calloc((size_t)et->nh, sizeof *et->heaters);
  R2I2_CHECK_GOTO(rc, fail, et->heaters, R2I2_MEMORY, "cannot allocate %d heaters", et->nh);
  R2I2_CALL_GOTO(rc, fail, alloc_arrays(et));
  R2I2_CALL_GOTO(rc, fail, et_geometry_build(m, &et->g));
  for (int h = 0; h < et->nh; ++h)
    R2I2_CALL_GOTO(rc, fail, et_heater_build(et, h));
  R2I2_CALL_GOTO(rc, fail, et_sheet_build(et));
  R2I2_CALL_GOTO(rc, fail, et_convection_setup(et));
  for (int i = 0; i < et->neq - ET_NENERGY; ++i)
    et->y[i] = et->t_amb;
  et_temperature_from_state(et, et->y);
  et_sheet_coefficients(et, 0);
  et_lumped_constants(et);
  int layered = et->fidelity == R2I2_FIDELITY_LAYERED;
  R2I2_CALL_GOTO(rc, fail, et_cvode_create(et->neq, et_jac_nnz(et), et->neq - ET_NENERGY, ts->rtol, ts->atol,
                                           1e-9, ts->max_step, et_rhs, layered ? NULL : et_jac,
                                           layered ? et_psetup : NULL, layered ? et_psolve : NULL, et, &et->cv));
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
  if (et->heaters)
    for (int h = 0; h < et->nh; ++h)
      et_heater_free(&et->heaters[h]);
  free(et->heaters);
  et_geometry_free(&et->g);
  et_sheet_free(et);
  double *arrays[] = {et->cap, et->aface, et->grad, et->gedge, et->src, et->temperature, et->coef.cap, et->coef.cond,
                      et->coef.expose, et->coef.emis, et->tel, et->joule, et->lc, et->la, et->lh_rad, et->y, et->ys,
                      et->gv, et->pa, et->pm, et->pc};
  for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; ++k)
    free(arrays[k]);
  r2i2_spd_destroy(&et->steady_spd);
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

static int root_fn(double t, const double *y, double *g, void *user)
{
  r2i2_et *et = user;
  g[0] = et_max_temperature(et, y, NULL) - et->threshold;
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

static int begin_stage(r2i2_et *et, int stage, double t0, double t1)
{
  const r2i2_stage *st = &et->c->stages[stage];
  if (et->stage >= 0)
    et->stored_prev += et_stored(et, et->y) - et->stored_stage0;
  et->stage = stage;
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
  R2I2_CALL(et_cvode_restart(et->cv, t0, et->y, t1, et->threshold > 0 ? root_fn : NULL));
  return 0;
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
  if (tmax < ET_RUNAWAY_TEMPERATURE)
    return 0;
  const r2i2_stage *st = &et->c->stages[et->stage];
  if (et->fidelity == R2I2_FIDELITY_LUMPED)
    R2I2_FAIL(R2I2_NUMERIC, "stage '%s': heater '%s' reached %.6g K at t = %.6g s (above %.0f K): thermal runaway",
              st->name, et->c->layout.heaters[at].name, tmax, t, ET_RUNAWAY_TEMPERATURE);
  R2I2_FAIL(R2I2_NUMERIC,
            "stage '%s': node %d at (%.3f, %.3f) mm reached %.6g K at t = %.6g s (above %.0f K): thermal runaway or "
            "divergence; lower the drive (a current drive runs away when I^2 R0 alpha exceeds the heater's losses)",
            st->name, at, 1e3 * et->m->xy[2 * at], 1e3 * et->m->xy[2 * at + 1], tmax, t, ET_RUNAWAY_TEMPERATURE);
}

int r2i2_et_advance(r2i2_et *et, int stage, double t0, double t1, double *t_end)
{
  *t_end = t1;
  R2I2_CHECK(stage >= 0 && stage < et->c->nstages && t1 >= t0, R2I2_USAGE, "bad stage %d or interval [%g, %g]",
             stage, t0, t1);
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
    R2I2_CALL(et_cvode_stop_time(et->cv, t1));
  }
  double interval = et->sample_interval > 0 ? et->sample_interval : et->c->stages[stage].duration / 200.0;
  double t = t0;
  while (t < t1) {
    int root = 0;
    R2I2_CALL(et_cvode_step(et->cv, t1, &t, &root));
    const double *y = et_cvode_state(et->cv);
    R2I2_CALL(check_health(et, y, t));
    while (et->t_sample + interval < t - 1e-12 * interval) {
      et->t_sample += interval;
      R2I2_CALL(et_cvode_state_at(et->cv, et->t_sample, et->ys));
      R2I2_CALL(emit(et, et->t_sample, et->ys));
    }
    memcpy(et->y, y, (size_t)et->neq * sizeof *y);
    if (root) {
      et->event_fired = 1;
      break;
    }
    R2I2_CALL(update_current(et, et->y, 0));
  }
  et->t = t;
  *t_end = t;
  et_temperature_from_state(et, et->y);
  R2I2_CALL(emit(et, t, et->y));
  et_temperature_from_state(et, et->y);
  return 0;
}

/* Newton on the steady sheet equations with the SPD solver; sigma(T) by an outer
 * fixed point until the conductances settle to 1e-10. */
static int steady_matrix(r2i2_et *et)
{
  int n = et->nnodes, nnz = 0;
  int *colptr = calloc((size_t)n + 1, sizeof *colptr);
  int *rowind = malloc((size_t)et->rowptr[n] * sizeof *rowind);
  et->steady_map = malloc((size_t)et->rowptr[n] * sizeof *et->steady_map);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, colptr && rowind && et->steady_map, R2I2_MEMORY, "cannot allocate the steady solver");
  /* the conductance is symmetric: column j of its upper triangle is row j up to j */
  for (int j = 0; j < n; ++j) {
    for (int k = et->rowptr[j]; k < et->rowptr[j + 1]; ++k)
      if (et->colind[k] <= j) {
        rowind[nnz] = et->colind[k];
        et->steady_map[nnz++] = k;
      }
    colptr[j + 1] = nnz;
  }
  et->steady_nnz = nnz;
  rc = r2i2_spd_create(n, colptr, rowind, &et->steady_spd);
done:
  free(colptr);
  free(rowind);
  return rc;
}

int r2i2_et_steady(r2i2_et *et, int stage)
{
  R2I2_CHECK(et->fidelity == R2I2_FIDELITY_SHEET, R2I2_USAGE, "the steady solve is for the 'sheet' fidelity");
  R2I2_CHECK(stage >= 0 && stage < et->c->nstages, R2I2_USAGE, "no stage %d", stage);
  if (!et->steady_spd)
    R2I2_CALL(steady_matrix(et));
  R2I2_CALL(begin_stage(et, stage, 0.0, 1.0));
  int n = et->nnodes, nnz = et->steady_nnz;
  double *r = malloc((size_t)n * sizeof *r), *dT = malloc((size_t)n * sizeof *dT);
  int rc = 0;
  R2I2_CHECK_GOTO(rc, done, r && dT, R2I2_MEMORY, "cannot allocate the steady solve");
  double ta = et->t_amb, ta4 = ta * ta * ta * ta;
  for (int outer = 0; outer < 100; ++outer) {
    double step = 0;
    for (int it = 0; it < 50; ++it) {
      double *val = r2i2_spd_values(et->steady_spd);
      for (int k = 0; k < n; ++k) {
        double T = et->y[k], ku = 0;
        for (int p = et->rowptr[k]; p < et->rowptr[k + 1]; ++p)
          ku += et->kval[p] * et->y[et->colind[p]];
        double dq;
        r[k] = et->src[k] - ku - et_conv_loss(et, k, T, &dq) - et->gedge[k] * (T - ta) -
               et->grad[k] * (T * T * T * T - ta4);
      }
      for (int p = 0, col = 0; p < nnz && col < n; ++col)
        for (; p < nnz && et->steady_map[p] < et->rowptr[col + 1]; ++p) {
          int k = et->steady_map[p];
          val[p] = et->kval[k];
          if (k == et->diag[col]) {
            double T = et->y[col], dq;
            et_conv_loss(et, col, T, &dq);
            val[p] += dq + et->gedge[col] + 4.0 * et->grad[col] * T * T * T;
          }
        }
      R2I2_CALL_GOTO(rc, done, r2i2_spd_factor(et->steady_spd, "the steady heat equations"));
      R2I2_CALL_GOTO(rc, done, r2i2_spd_solve(et->steady_spd, r, dT));
      step = 0;
      for (int k = 0; k < n; ++k) {
        et->y[k] += dT[k];
        step = fmax(step, fabs(dT[k]));
      }
      R2I2_CHECK_GOTO(rc, done, isfinite(step), R2I2_NUMERIC, "the steady heat solve diverged");
      if (step < 1e-10 * ta)
        break;
    }
    double change = 0;
    for (int h = 0; h < et->nh; ++h) {
      double ch = 0;
      et_element_temperatures(et, et->y, 0);
      et_heater_sigma(&et->heaters[h], et->tel, &ch);
      change = fmax(change, ch);
    }
    if (change < 1e-10)
      break;
    R2I2_CALL_GOTO(rc, done, update_current(et, et->y, 1));
  }
  et_temperature_from_state(et, et->y);
  et->stage = -1; /* the next advance restarts from this state */
done:
  free(r);
  free(dT);
  return rc;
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
  e->input = y[n];
  e->convection = y[n + 1];
  e->radiation = y[n + 2];
  e->edge = y[n + 3];
  e->stored = et->stored_prev + (et->stage >= 0 ? et_stored(et, y) - et->stored_stage0 : et_stored(et, y));
}

void r2i2_et_stats(const r2i2_et *et, long *steps, long *jac_evals, long *current_solves)
{
  long nf;
  et_cvode_stats(et->cv, steps, &nf, jac_evals);
  *current_solves = et->resolves;
}
