/* r2i2 membrane — the quasi-static solver's path (newton.h, docs/membrane.md
 * "Quasi-static solver"): load levels from rest to the stage pressure, Newton with a
 * line search and the tension shift at each, the stability of each equilibrium from the
 * factorisation and inverse iteration, a branch switch along the critical mode where it
 * is lost, and the state written back to the model. The energy is newton_model.c's. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "la/rotation.h"
#include "physics/membrane/newton_private.h"

void r2i2_mem_newton_settings_default(r2i2_mem_newton_settings *s)
{
  *s = (r2i2_mem_newton_settings){1e-8, 1e-4, 40, 1.0 / 64.0, 200, 2000, 8.0, 30, NULL, NULL};
}

static void note(const r2i2_mem_newton_settings *set, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(const r2i2_mem_newton_settings *set, const char *fmt, ...)
{
  if (!set->note)
    return;
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  set->note(set->note_ctx, buf);
}

/* q->x = the model's current positions */
static void load_positions(r2i2_mem_newton *q)
{
  const r2i2_mem *m = q->m;
  for (int d = 0; d < q->nd; ++d) {
    q->x[3 * d] = m->x[d];
    q->x[3 * d + 1] = m->y[d];
    q->x[3 * d + 2] = m->z[d];
  }
}

/* The force scale of the residual at level pressure p: |p| A, not below 1e-3 of the
 * path's largest pressure (the levels near rest) */
static double level_scale(const r2i2_mem_newton *q, double p, double pmax)
{
  return fmax(fabs(p), 1e-3 * pmax) * q->area;
}

/* ---- Newton at one load level ---- */

typedef struct {
  int converged, iterations;
  int factored_unshifted;       /* the last Newton step's Hessian factored without a shift */
  double residual, energy;
} level_result;

static int newton_level(r2i2_mem_newton *q, double p, double pscale, double tol, int max_it,
                        const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st, level_result *lr)
{
  const int n = q->n;
  *lr = (level_result){0, 0, 0, NAN, NAN};
  q->tref = fabs(p) * sqrt(q->area > 0 ? q->area : 1e-4);
  double shrink = 4.0; /* the next iteration's first shift: the last one over this */
  for (int it = 0; it <= max_it; ++it) {
    double t0 = r2i2_newton_clock();
    double pi = r2i2_mem_newton_energy(q, q->x, p, q->g, q->hv);
    st->t_assembly += r2i2_newton_clock() - t0;
    double res = r2i2_newton_norm2(q->g, n) / pscale;
    lr->residual = res;
    lr->energy = pi;
    if (!isfinite(pi) || !isfinite(res))
      return 0; /* a degenerate state: the caller cuts the step */
    if (res <= tol) {
      lr->converged = 1;
      return 0;
    }
    if (it == max_it)
      return 0;
    lr->iterations++;
    st->iterations++;
    /* the modified Hessian: the smallest tension shift (up by tens) that factors */
    double tau = q->tau > 0 ? q->tau / shrink : 0.0;
    int pd = 0, first_failed = 0;
    for (int tries = 0; tries < 30; ++tries) {
      if (tau > 0 && tau < 1e-8)
        tau = 1e-8;
      R2I2_CALL(r2i2_mem_newton_factor(q, tau, R2I2_NEWTON_SHIFT_TENSION, &pd, st));
      if (pd)
        break;
      first_failed |= tries == 0;
      /* a bold first try that failed: the last shift over 4 next, then up by tens */
      tau = tries == 0 && shrink > 4.0 && q->tau > 0 ? q->tau / 4.0 : tau > 0 ? 10.0 * tau : 1e-8;
    }
    R2I2_CHECK(pd, R2I2_NUMERIC,
               "membrane quasi-static: no tension shift up to %.3g N/m makes the Hessian positive definite at %.6g Pa",
               tau * q->tref, p);
    q->tau = tau < 1e-8 ? 0.0 : tau;
    lr->factored_unshifted = q->tau == 0.0;
    for (int i = 0; i < n; ++i)
      q->t[i] = -q->g[i];
    R2I2_CALL(r2i2_mem_newton_apply_inverse(q, q->t, q->d, st));
    double slope = r2i2_newton_dot(q->g, q->d, n);
    if (!(slope < 0))
      return 0;
    /* the quadratic model's decrease along the step, with the unshifted Hessian */
    r2i2_mem_newton_hess_mult(q, q->d, q->t);
    double predicted = slope + 0.5 * r2i2_newton_dot(q->d, q->t, n), actual = NAN;
    /* backtracking on Pi (Armijo), with round-off room near the minimum */
    double alpha = 1.0, eround = 1e-12 * (fabs(pi) + fabs(p * q->vol));
    /* a full step whose predicted decrease is below the energy's round-off: accepted
     * (the quadratic range, where the residual, not Pi, measures progress) */
    int accepted = -slope <= 1e-11 * (fabs(pi) + fabs(p * q->vol));
    if (accepted)
      for (int i = 0; i < n; ++i)
        q->xt[i] = q->x[i] + q->d[i];
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      for (int i = 0; i < n; ++i)
        q->xt[i] = q->x[i] + alpha * q->d[i];
      t0 = r2i2_newton_clock();
      double pt = r2i2_mem_newton_energy(q, q->xt, p, NULL, NULL);
      st->t_assembly += r2i2_newton_clock() - t0;
      if (isfinite(pt) && pt <= pi + 1e-4 * alpha * slope + eround) {
        accepted = 1;
        actual = pt - pi;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted)
      return 0;
    /* the shift follows the model's quality, as a trust region's radius would: a full
     * step that achieved most of the predicted decrease lets the next try a much smaller
     * shift; a poor or shortened one keeps it near */
    double rho = isfinite(actual) && predicted < 0 ? actual / predicted : 1.0;
    shrink = alpha < 1.0 || rho < 0.25 ? 2.0 : rho < 0.75 || first_failed ? 4.0 : 32.0;
    memcpy(q->x, q->xt, (size_t)n * sizeof(double));
  }
  return 0;
}

/* After a converged level (its Hessian assembled at q->x): the unshifted factorisation
 * decides stability; the lowest eigenvalue comes from inverse iteration. */
static int certify(r2i2_mem_newton *q, int eigen_iterations, r2i2_mem_newton_status *st, int *stable, double *lambda)
{
  int pd = 0;
  R2I2_CALL(r2i2_mem_newton_factor(q, 0.0, R2I2_NEWTON_SHIFT_UNIFORM, &pd, st));
  *stable = pd;
  if (!pd) { /* a uniform shift that factors, for the eigenvector of H */
    double s = 1e-6;
    for (int tries = 0; tries < 30 && !pd; ++tries, s *= 4.0)
      R2I2_CALL(r2i2_mem_newton_factor(q, s, R2I2_NEWTON_SHIFT_UNIFORM, &pd, st));
    R2I2_CHECK(pd, R2I2_NUMERIC, "membrane quasi-static: the Hessian is too indefinite to factor with a shift");
  }
  *lambda = NAN;
  if (eigen_iterations > 0 || !*stable)
    R2I2_CALL(r2i2_mem_newton_lowest_eigen(q, eigen_iterations > 0 ? eigen_iterations : 30, lambda, st));
  return 0;
}

/* A free device's equilibrium is defined up to a rigid motion; the one written is
 * the best fit (least squares over the nodes) to the flat reference sheets, the
 * placement the explicit solver keeps for a symmetric device (no net force or moment):
 * centroids matched, then the rotation of Wahba's problem. */
static void place(const r2i2_mem_newton *q, const double *x, double *out)
{
  const r2i2_mem *m = q->m;
  const int nd = q->nd;
  if (m->p.clamped) {
    memcpy(out, x, 3 * (size_t)nd * sizeof(double));
    return;
  }
  double *ref = q->t; /* scratch: the reference positions, then the centred current ones */
  for (int i = 0; i < m->nn; ++i) {
    int ids[2] = {m->top[i], m->bot[i]};
    for (int s = 0; s < 2; ++s) {
      ref[3 * ids[s]] = m->p.xy[2 * i];
      ref[3 * ids[s] + 1] = m->p.xy[2 * i + 1];
      ref[3 * ids[s] + 2] = 0.0;
    }
  }
  double cx[3] = {0, 0, 0}, cr[3] = {0, 0, 0};
  for (int d = 0; d < nd; ++d)
    for (int k = 0; k < 3; ++k) {
      cx[k] += x[3 * d + k] / nd;
      cr[k] += ref[3 * d + k] / nd;
    }
  for (int d = 0; d < nd; ++d)
    for (int k = 0; k < 3; ++k) {
      ref[3 * d + k] -= cr[k];
      out[3 * d + k] = x[3 * d + k] - cx[k];
    }
  double R[9];
  r2i2_la_best_rotation(nd, out, ref, NULL, R);
  for (int d = 0; d < nd; ++d) {
    double u[3] = {out[3 * d], out[3 * d + 1], out[3 * d + 2]};
    for (int k = 0; k < 3; ++k)
      out[3 * d + k] = R[3 * k] * u[0] + R[3 * k + 1] * u[1] + R[3 * k + 2] * u[2] + cr[k];
  }
}

static void write_back(r2i2_mem_newton *q, const double *x, double p)
{
  r2i2_mem *m = q->m;
  place(q, x, q->w);
  x = q->w;
  for (int d = 0; d < q->nd; ++d) {
    m->x[d] = x[3 * d];
    m->y[d] = x[3 * d + 1];
    m->z[d] = x[3 * d + 2];
    m->vx[d] = m->vy[d] = m->vz[d] = 0.0;
  }
  m->ke = 0.0;
  m->contact = 0; /* positive pressures only: the sheets are apart */
  r2i2_mem_refresh(m, p);
}

int r2i2_mem_newton_gradient(r2i2_mem_newton *q, double p, double *grad, double *energy)
{
  load_positions(q);
  *energy = r2i2_mem_newton_energy(q, q->x, p, grad, NULL);
  return 0;
}

double r2i2_mem_newton_hessian_error(r2i2_mem_newton *q, double p, double h)
{
  const int n = q->n;
  load_positions(q);
  r2i2_mem_newton_random_free(q, 7919u, q->v); /* a fixed direction on the free coordinates */
  r2i2_mem_newton_energy(q, q->x, p, q->g, q->hv);
  r2i2_mem_newton_hess_mult(q, q->v, q->w);
  for (int i = 0; i < n; ++i)
    q->xt[i] = q->x[i] + h * q->v[i];
  r2i2_mem_newton_energy(q, q->xt, p, q->d, NULL);
  for (int i = 0; i < n; ++i)
    q->xt[i] = q->x[i] - h * q->v[i];
  r2i2_mem_newton_energy(q, q->xt, p, q->t, NULL);
  double err = 0, ref = 0;
  for (int i = 0; i < n; ++i) {
    double fd = (q->d[i] - q->t[i]) / (2 * h);
    err = fmax(err, fabs(fd - q->w[i]));
    ref = fmax(ref, fabs(q->w[i]));
  }
  return err / ref;
}

int r2i2_mem_newton_certify(r2i2_mem_newton *q, double p, int eigen_iterations, r2i2_mem_newton_status *st)
{
  double t_start = r2i2_newton_clock();
  memset(st, 0, sizeof *st);
  st->lambda_min = NAN;
  st->p_bifurcation = NAN;
  for (int i = 0; i < q->n; ++i)
    st->unknowns += !q->fixed[i];
  load_positions(q);
  double t0 = r2i2_newton_clock();
  double pi = r2i2_mem_newton_energy(q, q->x, p, q->g, q->hv);
  st->t_assembly = r2i2_newton_clock() - t0;
  R2I2_CHECK(isfinite(pi), R2I2_NUMERIC, "membrane: the state to certify has a non-finite energy");
  st->energy = pi;
  st->residual = r2i2_newton_norm2(q->g, q->n) / (fabs(p) * (q->area > 0 ? q->area : 1.0));
  R2I2_CALL(certify(q, eigen_iterations, st, &st->stable, &st->lambda_min));
  st->lambda_scale = q->dscale;
  st->factor_nnz = r2i2_la_spd_factor_nnz(q->spd);
  st->t_total = r2i2_newton_clock() - t_start;
  return 0;
}

/* The pressure work over [pa, pb] from the volumes and, where known, their slopes dV/dp
 * (cubic Hermite V(p)): W = pb Vb - pa Va - int V dp. */
static double level_work(double pa, double pb, double va, double vb, double sa, double sb)
{
  double h = pb - pa, iv = 0.5 * h * (va + vb);
  if (isfinite(sa) && isfinite(sb))
    iv += h * h / 12.0 * (sa - sb);
  return pb * vb - pa * va - iv;
}

/* ---- The load path ---- */

typedef struct {
  double p, p0, pmax;     /* the stage pressure, the path's start, the residual scale's */
  double lam, growth;     /* load fraction reached, next ratio */
  double first;           /* the first level's fraction */
  int tried_whole;        /* the whole load tried as the first level */
  double pl, vl, sl;      /* the last equilibrium's pressure, volume, dV/dp */
  double pi0, ke0, diss0; /* the start's energy Pi, kinetic energy and dissipation */
  int have_tangent;       /* q->tan holds the last equilibrium's dx/dp */
  double t_start;
} load_path;

/* Starts the path at the model's state: the status, the checks, the starting volume. */
static int start_path(r2i2_mem_newton *q, double p, const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st,
                      load_path *path)
{
  r2i2_mem *m = q->m;
  const int n = q->n;
  double t_start = r2i2_newton_clock();
  memset(st, 0, sizeof *st);
  st->lambda_min = NAN;
  st->p_bifurcation = NAN;
  st->unknowns = 0;
  for (int i = 0; i < n; ++i)
    st->unknowns += !q->fixed[i];
  for (int c = 0; c < m->ch.n; ++c)
    R2I2_CHECK(m->ciso[c] != CH_GAS, R2I2_CASE,
               "membrane: the quasi-static solver holds every chamber at the applied pressure; chamber %d keeps "
               "trapped gas (an inlet cut it off); use solver.membrane.method: explicit for this stage",
               c);
  load_positions(q);
  /* sheets last held by vacuum lie pressed together, nearly flat: the path starts at
   * 0 Pa from there (the vacuum's release does no work at their near-zero volume) */
  const double p0 = fmax(m->pres, 0.0);
  const double pmax = fmax(fabs(p), fabs(p0));
  R2I2_CHECK(p > 0 && p0 >= 0 && q->area > 0, R2I2_CASE,
             "membrane quasi-static: inflation only (stage pressure %.6g Pa from %.6g Pa, pressurised area %.3g m^2): "
             "vacuum and the sheets pressed together are the explicit solver's",
             p, p0, q->area);
  const double first = p0 == 0.0 ? set->first_fraction : 1.0;
  memcpy(q->xs, q->x, (size_t)n * sizeof(double));
  double pi0 = r2i2_mem_newton_energy(q, q->x, p0, NULL, NULL), ke0 = 0.0;
  R2I2_CHECK(isfinite(pi0), R2I2_NUMERIC, "membrane quasi-static: the starting state has a non-finite energy");
  for (int d = 0; d < m->ndof; ++d)
    ke0 += 0.5 * m->mass[d] * (m->vx[d] * m->vx[d] + m->vy[d] * m->vy[d] + m->vz[d] * m->vz[d]);
  *path = (load_path){p, p0, pmax, 0.0, 2.0, first, first >= 1.0, p0, q->vol, NAN, pi0, ke0, m->diss, 0, t_start};
  return 0;
}

/* Moves q->x along the last equilibrium's tangent dx/dp = H^-1 grad V to pn where that
 * lowers the energy (the predictor). */
static void predict(r2i2_mem_newton *q, const load_path *path, double pn)
{
  const int n = q->n;
  if (!path->have_tangent)
    return;
  for (int i = 0; i < n; ++i)
    q->xt[i] = q->x[i] + (pn - path->pl) * q->tan[i];
  double a = r2i2_mem_newton_energy(q, q->x, pn, NULL, NULL), b = r2i2_mem_newton_energy(q, q->xt, pn, NULL, NULL);
  if (isfinite(b) && b < a)
    memcpy(q->x, q->xt, (size_t)n * sizeof(double));
}

/* A level that did not converge: back to the last equilibrium with a smaller step (0),
 * or a failure where there is no step left to cut. */
static int cut_step(r2i2_mem_newton *q, const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st,
                    load_path *path, double pn, const level_result *lr)
{
  const int n = q->n;
  if (path->p0 == path->p) { /* no load step to cut: the caller follows the path instead */
    write_back(q, q->xs, path->p);
    st->cut_steps++;
    st->t_total = r2i2_newton_clock() - path->t_start;
    R2I2_FAIL(R2I2_NUMERIC,
              "membrane quasi-static: Newton at %.6g Pa from the given shape did not converge in %d iterations "
              "(residual %.3e)",
              path->p, lr->iterations, lr->residual);
  }
  st->cut_steps++;
  memcpy(q->x, q->xs, (size_t)n * sizeof(double));
  q->tau = 0.0;
  note(set, "membrane quasi-static: Newton did not converge at %.6g Pa in %d iterations (residual %.3e); "
            "the load step is cut",
       pn, lr->iterations, lr->residual);
  if (path->lam == 0.0) { /* the whole load once (a slack sheet's shape barely depends on it), then smaller */
    double first = path->first;
    first = path->tried_whole || first >= 1.0 ? (first >= 1.0 ? set->first_fraction : first) * 0.25 : 1.0;
    path->first = first;
    path->tried_whole |= first >= 1.0;
    R2I2_CHECK(first > 1e-9, R2I2_NUMERIC,
               "membrane quasi-static: no first load step converges (residual %.3e at %.6g Pa)", lr->residual, pn);
    return 0;
  }
  path->growth = sqrt(path->growth);
  if (path->growth < 1.0 + 1e-4) {
    write_back(q, q->xs, path->pl);
    R2I2_FAIL(R2I2_NUMERIC,
              "membrane quasi-static: the load path cannot be followed beyond %.6g Pa (of %.6g Pa): Newton "
              "fails on every step from there (last residual %.3e); the shape at %.6g Pa is kept",
              path->pl, path->p, lr->residual, path->pl);
  }
  return 0;
}

/* At an unstable equilibrium, up to three branch switches: Newton from either side
 * along the critical mode q->v, to the lower of the two states (a snap). */
static int switch_branch(r2i2_mem_newton *q, const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st,
                         const load_path *path, double pn, double tol, int final, level_result *lr, int *stable,
                         double *lambda)
{
  r2i2_mem *m = q->m;
  const int n = q->n;
  for (int sw = 0; !*stable && sw < 3; ++sw) {
    if (st->bifurcations == 0)
      st->p_bifurcation = pn;
    st->bifurcations++;
    double vmax = 0, box = sqrt(q->area > 0 ? q->area : 1e-4);
    for (int i = 0; i < n; ++i)
      vmax = fmax(vmax, fabs(q->v[i]));
    double eps = 1e-3 * box / (vmax > 0 ? vmax : 1.0), best = INFINITY, pi_saddle = lr->energy;
    int way = 0;
    memcpy(q->xs, q->x, (size_t)n * sizeof(double));
    double *bestx = q->w; /* the better branch's state (w is free until the next certify) */
    for (int s = -1; s <= 1; s += 2) {
      for (int i = 0; i < n; ++i)
        q->x[i] = q->xs[i] + s * eps * q->v[i];
      q->tau = 0.0;
      level_result lb;
      R2I2_CALL(newton_level(q, pn, level_scale(q, pn, path->pmax), tol, set->max_iterations, set, st, &lb));
      if (lb.converged && lb.energy < best) {
        best = lb.energy;
        way = s;
        memcpy(bestx, q->x, (size_t)n * sizeof(double));
      }
    }
    if (way == 0) {
      memcpy(q->x, q->xs, (size_t)n * sizeof(double));
      note(set, "membrane quasi-static: the equilibrium at %.6g Pa is unstable (lowest eigenvalue %.3g N/m) and "
                "neither way along its critical mode converged; the path goes on from it",
           pn, *lambda);
      break;
    }
    memcpy(q->x, bestx, (size_t)n * sizeof(double));
    m->diss += pi_saddle - best; /* a snap: the energy the jump releases */
    note(set, "membrane quasi-static: at %.6g Pa the equilibrium on the path is unstable (lowest Hessian "
              "eigenvalue %.3g N/m); it leaves along the critical mode (%s side) to a state %.4g mJ lower",
         pn, *lambda, way > 0 ? "+" : "-", 1e3 * (pi_saddle - best));
    double pi = r2i2_mem_newton_energy(q, q->x, pn, q->g, q->hv);
    lr->energy = pi;
    lr->residual = r2i2_newton_norm2(q->g, n) / (level_scale(q, pn, path->pmax));
    R2I2_CALL(certify(q, final ? set->eigen_iterations : 0, st, stable, lambda));
  }
  return 0;
}

/* Accepts the equilibrium at pn (load fraction next): its tangent and dV/dp (from the
 * factor of H when stable), the pressure work over the level, the status. */
static int accept_level(r2i2_mem_newton *q, const r2i2_mem_newton_settings *set, r2i2_mem_newton_status *st,
                        load_path *path, double pn, double next, const level_result *lr, int stable, double lambda)
{
  r2i2_mem *m = q->m;
  const int n = q->n;
  double vn = q->vol, sn = NAN;
  path->have_tangent = 0;
  if (stable) {
    R2I2_CALL(r2i2_mem_newton_apply_inverse(q, q->gv, q->tan, st));
    sn = r2i2_newton_dot(q->gv, q->tan, n);
    path->have_tangent = isfinite(sn);
  }
  note(set, "membrane quasi-static: load step %d at %.6g Pa: %s in %d Newton iterations (%d factorisations so far), "
            "residual %.3e, %.2f s so far",
       st->load_steps + 1, pn, stable ? "a stable equilibrium" : "an equilibrium, not stable,", lr->iterations,
       st->factorizations, lr->residual, r2i2_newton_clock() - path->t_start);
  m->work += level_work(path->pl, pn, path->vl, vn, path->sl, sn);
  if (st->path_n < R2I2_NEWTON_PATH_MAX) {
    st->path_p[st->path_n] = pn;
    st->path_v[st->path_n] = vn;
    st->path_n++;
  }
  path->pl = pn;
  path->vl = vn;
  path->sl = sn;
  path->lam = next;
  st->load_steps++;
  st->residual = lr->residual;
  st->energy = lr->energy;
  st->stable = stable;
  st->lambda_min = lambda;
  st->lambda_scale = q->dscale;
  memcpy(q->xs, q->x, (size_t)n * sizeof(double));
  return 0;
}

/* The next ratio from this step's effort: up to a dozen iterations a step is cheaper
 * than more, smaller steps (the converged 28x28 mesh: 7 steps and 127 iterations
 * against 27 and 199 for ratios kept near 4-8 iterations a step, the same angle to
 * 4e-6 deg; docs/performance.md). */
static double next_growth(const r2i2_mem_newton_settings *set, double growth, int iterations)
{
  if (iterations <= 6)
    growth = fmin(set->max_growth, growth * growth);
  else if (iterations <= 12)
    growth = fmin(set->max_growth, growth * 1.5);
  else if (iterations >= 24)
    growth = fmax(1.1, sqrt(growth));
  return growth;
}

int r2i2_mem_newton_solve(r2i2_mem_newton *q, double p, const r2i2_mem_newton_settings *set,
                          r2i2_mem_newton_status *st)
{
  load_path path = {0}; /* start_path sets it */
  R2I2_CALL(start_path(q, p, set, st, &path));
  level_result lr = {0};
  while (st->load_steps + st->cut_steps < set->max_load_steps) {
    if (st->iterations >= set->max_total_iterations) {
      write_back(q, q->xs, path.pl);
      st->t_total = r2i2_newton_clock() - path.t_start;
      R2I2_FAIL(R2I2_NUMERIC,
                "membrane quasi-static: %d Newton iterations (the budget) took the load only to %.6g Pa of %.6g Pa "
                "(%d load steps, %d cut); the shape at %.6g Pa is kept",
                st->iterations, path.pl, p, st->load_steps, st->cut_steps, path.pl);
    }
    double next = path.lam == 0.0 ? path.first : fmin(1.0, path.lam * path.growth);
    if (next > 1.0 - 1e-12)
      next = 1.0;
    double pn = path.p0 + next * (p - path.p0);
    predict(q, &path, pn);
    const int final = next >= 1.0;
    const double tol = final ? set->residual_tol : fmax(set->residual_tol, set->path_tol);
    /* the first level from rest finds the shape (an inextensible sheet takes nearly its
     * whole shape at any pressure): it may take several times the iterations of a step;
     * every other level, and Newton at the stage pressure from a given shape, twice
     * max_iterations (the branch switch's tries keep max_iterations) */
    const int at_load = path.p0 == p; /* Newton at the stage pressure from a given shape (nested iteration) */
    const int max_it = (path.lam == 0.0 && !at_load ? 5 : 2) * set->max_iterations;
    R2I2_CALL(newton_level(q, pn, level_scale(q, pn, path.pmax), tol, max_it, set, st, &lr));
    if (!lr.converged) {
      R2I2_CALL(cut_step(q, set, st, &path, pn, &lr));
      continue;
    }
    /* an equilibrium: stable or not, and a branch switch where it is not; on the path,
     * the last Newton step's unshifted LL^T (a step away from the equilibrium) stands
     * for its inertia; the final state is certified at itself */
    int stable = lr.factored_unshifted && !final && lr.iterations > 0;
    double lambda = NAN;
    if (!stable)
      R2I2_CALL(certify(q, final ? set->eigen_iterations : 0, st, &stable, &lambda));
    R2I2_CALL(switch_branch(q, set, st, &path, pn, tol, final, &lr, &stable, &lambda));
    R2I2_CALL(accept_level(q, set, st, &path, pn, next, &lr, stable, lambda));
    path.growth = next_growth(set, path.growth, lr.iterations);
    if (path.lam >= 1.0) {
      st->converged = 1;
      break;
    }
  }
  if (path.p0 == p) {
    /* Newton at the stage pressure from a shape not at rest there (a transition's explicit
     * part, a coarser mesh's shape): the work is p dV exactly, and what the real sheets'
     * damping would take on the way, the fall of Pi and the kinetic energy left, counts
     * as dissipated (this includes any snap of a branch switch) */
    double pi1 = r2i2_mem_newton_energy(q, q->x, p, NULL, NULL);
    q->m->diss = path.diss0 + path.ke0 + (path.pi0 - pi1);
  }
  write_back(q, q->x, path.pl);
  st->factor_nnz = r2i2_la_spd_factor_nnz(q->spd);
  st->t_total = r2i2_newton_clock() - path.t_start;
  if (!st->converged)
    note(set, "membrane quasi-static: the load path stopped at %.6g Pa of %.6g Pa after %d load steps", path.pl, p,
         st->load_steps + st->cut_steps);
  return 0;
}
