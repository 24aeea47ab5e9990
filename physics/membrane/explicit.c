/* r2i2 membrane — the explicit solver (solver.h, docs/membrane.md): dynamic relaxation
 * to rest by central differences with lumped mass. A step is a few loops with no
 * allocation: the positions advance and are packed, the force pass (forces.c) adds the
 * nodal forces, and the velocities are updated (kinetic or Rayleigh damping); load
 * ramps and increments, the cohesive damage step, the history, the checkpoint state and
 * the accessors. Built at -O3 -fno-math-errno (CMakeLists.txt). */
#include "physics/membrane/solver.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "physics/membrane/mem_private.h"

/* Damage from the openings at the current positions (once per step, before the
 * forces), and the gas-entry rule: newly opened cohesive triangles take the pressure;
 * their volume at this moment is added to the reference of the pressure work (gas
 * enters the gap: no work jump). */
static void cohesive_step(r2i2_mem *m, double dt)
{
  m->d_coh += r2i2_coh_update(&m->coh, m->x, m->y, m->z, dt, m->p.coh_viscosity, &m->coh_grew);
  int k = r2i2_coh_open(&m->coh, m->p.tri, m->coh_new);
  for (int i = 0; i < k; ++i) {
    int j = m->coh_new[i], es[2] = {m->coh.etop[j], m->coh.ebot[j]};
    for (int s2 = 0; s2 < 2; ++s2) {
      int e = es[s2];
      m->ep[e] = m->pe[m->ek[e]].pres = 1;
      m->vol += r2i2_mem_element_volume(m, e);
    }
  }
  if (k > 0)
    m->coh_grew = 1;
}

/* Cohesive mode: the pressure forces times the displacement of the step (dt v). While
 * a seal pair has parted but its triangles have not opened, the pressurised surface
 * is not closed and the follower load is not p grad V of the volume sum: its work is
 * summed from the forces (trapezoid in time) instead. */
static double pressure_power(const r2i2_mem *m, double dt)
{
  double w = 0;
  for (int d = 0; d < m->ndof; ++d)
    w += m->fp[3 * d] * m->vx[d] + m->fp[3 * d + 1] * m->vy[d] + m->fp[3 * d + 2] * m->vz[d];
  return w * dt;
}

static void record(r2i2_mem *m, double res, double ratio)
{
  if (m->nhist == HIST_CAP) {
    for (int i = 0; i < HIST_CAP / 2; ++i)
      memcpy(&m->hist[HIST_COLS * i], &m->hist[HIST_COLS * 2 * i], HIST_COLS * sizeof(double));
    m->nhist = HIST_CAP / 2;
    m->hist_every *= 2;
  }
  double *r = &m->hist[HIST_COLS * m->nhist++];
  r[0] = (double)m->step_count;
  r[1] = m->t;
  r[2] = m->pres;
  r[3] = res;
  r[4] = ratio;
}

/* Load continuation: the pressure at the end of increment k of n on the way from ps to p
 * (exactly p at k = n, so one increment is the plain ramp). */
static double increment_end(double ps, double p, int k, int n)
{
  return k >= n ? p : ps + (p - ps) * ((double)k / n);
}

static double ramp(double p0, double p1, double tau, double T)
{
  if (T <= 0 || tau >= T)
    return p1;
  return p0 + (p1 - p0) * 0.5 * (1.0 - cos(M_PI * tau / T));
}

/* The element with the largest strain energy density (for the divergence message). */
static int worst_element(const r2i2_mem *m, double *dens)
{
  int w = -1;
  double best = -1;
  for (int k = 0; k < m->ne; ++k) { /* packed order: eu[k] is element eo[k]'s */
    double d = m->eu[k] / m->pe[k].w;
    if (!isfinite(d) || d > best) {
      best = d;
      w = m->eo[k];
      if (!isfinite(d))
        break;
    }
  }
  *dens = best;
  return w;
}

/* Quasi-static coupling: the device floats free (nothing holds it), and while a cohesive
 * pair has parted but its triangles have not opened the pressurised surface is not
 * closed, so the pressure has a small net force and moment that would carry the whole
 * device off as a rigid body (measured: 0.5 m and a large in-plane turn over 0.6 s of
 * pseudo-time, cases/release-strip). A quasi-static shape has no rigid motion: remove
 * the rigid part (translation and rotation about the centre of mass) of the velocities;
 * returns the kinetic energy removed (counted as dissipated). */
static double remove_rigid(r2i2_mem *m)
{
  const int nd = m->ndof;
  double M = 0, c[3] = {0, 0, 0}, P[3] = {0, 0, 0};
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d];
    M += w;
    c[0] += w * m->x[d];
    c[1] += w * m->y[d];
    c[2] += w * m->z[d];
    P[0] += w * m->vx[d];
    P[1] += w * m->vy[d];
    P[2] += w * m->vz[d];
  }
  if (!(M > 0))
    return 0.0;
  double V[3], Lm[3] = {0, 0, 0}, I[3][3] = {{0}};
  for (int a = 0; a < 3; ++a) {
    c[a] /= M;
    V[a] = P[a] / M;
  }
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d], r[3] = {m->x[d] - c[0], m->y[d] - c[1], m->z[d] - c[2]};
    double u[3] = {m->vx[d] - V[0], m->vy[d] - V[1], m->vz[d] - V[2]};
    Lm[0] += w * (r[1] * u[2] - r[2] * u[1]);
    Lm[1] += w * (r[2] * u[0] - r[0] * u[2]);
    Lm[2] += w * (r[0] * u[1] - r[1] * u[0]);
    double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        I[a][b] += w * ((a == b ? rr : 0.0) - r[a] * r[b]);
  }
  /* omega = I^-1 L (Cramer; I is symmetric positive definite for a sheet that is not a line) */
  double det = I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1]) - I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0]) +
               I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]);
  double om[3] = {0, 0, 0};
  if (det > 0) {
    double inv[3][3] = {{I[1][1] * I[2][2] - I[1][2] * I[2][1], I[0][2] * I[2][1] - I[0][1] * I[2][2],
                         I[0][1] * I[1][2] - I[0][2] * I[1][1]},
                        {I[1][2] * I[2][0] - I[1][0] * I[2][2], I[0][0] * I[2][2] - I[0][2] * I[2][0],
                         I[0][2] * I[1][0] - I[0][0] * I[1][2]},
                        {I[1][0] * I[2][1] - I[1][1] * I[2][0], I[0][1] * I[2][0] - I[0][0] * I[2][1],
                         I[0][0] * I[1][1] - I[0][1] * I[1][0]}};
    for (int a = 0; a < 3; ++a)
      om[a] = (inv[a][0] * Lm[0] + inv[a][1] * Lm[1] + inv[a][2] * Lm[2]) / det;
  }
  double ke0 = 0, ke1 = 0;
  for (int d = 0; d < nd; ++d) {
    if (m->minv[d] == 0)
      continue;
    double w = m->mass[d], r[3] = {m->x[d] - c[0], m->y[d] - c[1], m->z[d] - c[2]};
    ke0 += 0.5 * w * (m->vx[d] * m->vx[d] + m->vy[d] * m->vy[d] + m->vz[d] * m->vz[d]);
    m->vx[d] -= V[0] + om[1] * r[2] - om[2] * r[1];
    m->vy[d] -= V[1] + om[2] * r[0] - om[0] * r[2];
    m->vz[d] -= V[2] + om[0] * r[1] - om[1] * r[0];
    ke1 += 0.5 * w * (m->vx[d] * m->vx[d] + m->vy[d] * m->vy[d] + m->vz[d] * m->vz[d]);
  }
  return ke0 - ke1;
}

/* The velocity update of a step from the force sums (r2i2_mem_element_forces):
 * v <- ((1 - cr) v + dt f / m) / (1 + cr) with Rayleigh damping (damped = 1:
 * cr = alpha dt / 2, and the work it dissipates), v + dt f / m without (damped = 0, a
 * constant at each call: the same bits as cr = 0, without its factors 1 and 0); |f|^2
 * and the kinetic energy summed. */
static inline __attribute__((always_inline)) void velocity_update(r2i2_mem *m, double dt, double cr, int damped,
                                                                  double *r2_out, double *ke_out, double *dis_out)
{
  const double *restrict pf = m->pk + 4; /* the force sums (r2i2_mem_element_forces) */
  double *restrict vx = m->vx, *restrict vy = m->vy, *restrict vz = m->vz;
  const double *restrict minv = m->minv, *restrict mass = m->mass;
  const int nd = m->ndof;
  double r2 = 0, ke = 0, dis = 0;
#pragma omp parallel for schedule(static) num_threads(m->p.set.threads) reduction(+ : r2, ke, dis)
  for (int d = 0; d < nd; ++d) {
    double fx = pf[PK * d], fy = pf[PK * d + 1], fz = pf[PK * d + 2];
    double mi = minv[d];
    if (mi == 0)
      continue;
    r2 += fx * fx + fy * fy + fz * fz;
    double ux = vx[d], uy = vy[d], uz = vz[d], wx, wy, wz;
    if (damped) {
      wx = ((1 - cr) * ux + dt * mi * fx) / (1 + cr);
      wy = ((1 - cr) * uy + dt * mi * fy) / (1 + cr);
      wz = ((1 - cr) * uz + dt * mi * fz) / (1 + cr);
    } else {
      wx = ux + dt * mi * fx;
      wy = uy + dt * mi * fy;
      wz = uz + dt * mi * fz;
    }
    vx[d] = wx;
    vy[d] = wy;
    vz[d] = wz;
    ke += 0.5 * mass[d] * (wx * wx + wy * wy + wz * wz);
    if (damped) {
      double ax = 0.5 * (ux + wx), ay = 0.5 * (uy + wy), az = 0.5 * (uz + wz);
      dis += 2.0 * cr * mass[d] * (ax * ax + ay * ay + az * az);
    }
  }
  *r2_out = r2;
  *ke_out = ke;
  *dis_out = dis;
}

void r2i2_mem_set_tolerances(r2i2_mem *m, double residual_tol, double energy_tol)
{
  m->p.set.residual_tol = residual_tol;
  m->p.set.energy_tol = energy_tol;
}

int r2i2_mem_relax(r2i2_mem *m, double p, double max_time, long max_steps, r2i2_mem_status *st)
{
  memset(st, 0, sizeof *st);
  const r2i2_membrane_settings *set = &m->p.set;
  R2I2_CHECK(!m->resume || m->rx_p == p, R2I2_INTERNAL,
             "membrane: the relaxation resumed from a checkpoint was towards %.6g Pa, not %.6g Pa", m->rx_p, p);
  /* ps -> p in ninc increments; increment k ramps p0 -> pk over T and relaxes to the
   * tolerances before the next one starts (one increment: the plain ramp) */
  const double ps = m->resume ? m->rx_p0 : m->pres;
  /* quasi-static coupling: towards the pressure the state already has there is no ramp,
   * so the relaxation may converge as soon as it is at rest (not after a ramp_time) */
  const double T = m->quasi_static && ps == p ? 0.0 : set->ramp_time;
  const int ninc = set->increments > 1 && ps != p ? set->increments : 1;
  int k = m->resume ? m->rx_inc : 1;
  R2I2_CHECK(k >= 1 && k <= ninc, R2I2_INTERNAL, "membrane: the checkpoint resumes load increment %d of %d", k, ninc);
  double p0 = increment_end(ps, p, k - 1, ninc), pk = increment_end(ps, p, k, ninc);
  int iso_vacuum = 0;
  for (int c = 0; c < m->ch.n; ++c)
    iso_vacuum |= m->ciso[c] == CH_GAS && m->cp[c] < 0;
  m->contact = (p < 0 || ps < 0 || iso_vacuum) && m->nc > 0;
  const double dt = m->contact ? m->dt_contact : m->dt;
  const int rayleigh = set->damping == R2I2_DAMPING_RAYLEIGH, nd = m->ndof;
  const double cr = rayleigh ? 0.5 * m->p.rayleigh_alpha * dt : 0.0;
  double pscale = fmax(fabs(pk), fabs(p0)) * m->area_p;
  /* tau: pseudo-time in the increment (the ramp); el: in this call (max_time) */
  double tau = m->resume ? m->rx_tau : 0, el = m->resume ? m->rx_el : 0, pn = ramp(p0, pk, tau, T);
  r2i2_mem_element_forces(m, pn, 0, 0.0);
  double ke_prev = m->resume ? m->rx_ke_prev : m->ke, res = INFINITY, ratio = INFINITY;
  long n = m->resume ? m->rx_n : 0;
  const long n_start = n;
  m->resume = 0;
  for (;;) {
    if (m->hook && n > n_start) { /* a step boundary: the state a checkpoint can resume from */
      m->rx_p0 = ps;
      m->rx_p = p;
      m->rx_inc = k;
      m->rx_el = el;
      m->rx_tau = tau;
      m->rx_ke_prev = ke_prev;
      m->rx_n = n;
      R2I2_CALL(m->hook(m->hook_ctx, m));
    }
    /* gather, residual, velocity update */
    double r2, ke, dis;
    if (rayleigh)
      velocity_update(m, dt, cr, 1, &r2, &ke, &dis);
    else
      velocity_update(m, dt, 0.0, 0, &r2, &ke, &dis);
    if (m->quasi_static && m->coh.n > 0) { /* the free device's rigid drift (cohesive seals) */
      double rig = remove_rigid(m);
      m->diss += rig;
      ke -= rig;
    }
    m->diss += dis;
    res = pscale > 0 ? sqrt(r2) / pscale : 0.0;
    /* the energies are summed only where they are read: the convergence test once the
     * residual passes, the history sample, and a non-finite force */
    int sample = m->step_count % m->hist_every == 0;
    int finite = isfinite(ke) && isfinite(r2);
    ratio = NAN;
    if (sample || !finite || (tau >= T && res < set->residual_tol) || n >= max_steps ||
        (max_time > 0 && el >= max_time)) {
      r2i2_mem_sum_energy(m);
      double u = m->u_m + m->u_b + m->u_c + m->u_coh;
      ratio = u > 0 ? ke / u : (ke > 0 ? INFINITY : 0.0);
      finite = finite && isfinite(u);
    }
    if (!finite) {
      double dens;
      int w = worst_element(m, &dens);
      R2I2_FAIL(R2I2_NUMERIC,
                "membrane diverged at step %ld (pseudo-time %.6g s, dt %.3g s): kinetic/internal energy %.3g, "
                "element %d (strain energy density %.3g); lower solver.membrane.mass_scaling or add a ramp_time",
                m->step_count, m->t, dt, ratio, w, dens);
    }
    if (sample)
      record(m, res, ratio);
    if (tau >= T && res < set->residual_tol && ratio < set->energy_tol && !m->coh_grew) {
      if (k == ninc) {
        st->converged = 1;
        break;
      }
      ++k; /* this increment is at rest: start the next one from here */
      p0 = pk;
      pk = increment_end(ps, p, k, ninc);
      pscale = fmax(fabs(pk), fabs(p0)) * m->area_p;
      tau = 0;
    }
    if (n >= max_steps || (max_time > 0 && el >= max_time)) {
      st->stopped = 1;
      break;
    }
    /* kinetic damping: a kinetic energy peak has passed, stop every node */
    if (!rayleigh && ke < ke_prev) {
      m->diss += ke;
      memset(m->vx, 0, (size_t)nd * sizeof(double));
      memset(m->vy, 0, (size_t)nd * sizeof(double));
      memset(m->vz, 0, (size_t)nd * sizeof(double));
      ke = 0;
    }
    ke_prev = ke;
    m->ke = ke;
    /* x += dt v: in the force pass's packing loop, unless something reads the positions
     * before it (the cohesive damage update, the isolated chambers' volumes) */
    const int fuse = m->coh.n == 0 && !m->any_iso;
    if (!fuse) {
      double *restrict xs = m->x, *restrict ys = m->y, *restrict zs = m->z;
      const double *restrict vx = m->vx, *restrict vy = m->vy, *restrict vz = m->vz;
#pragma omp parallel for schedule(static) num_threads(set->threads)
      for (int d = 0; d < nd; ++d) {
        xs[d] += dt * vx[d];
        ys[d] += dt * vy[d];
        zs[d] += dt * vz[d];
      }
    }
    tau += dt;
    el += dt;
    m->t += dt;
    ++n;
    ++m->step_count;
    double wf = 0; /* cohesive mode: trapezoid of the pressure forces on the step */
    if (m->coh.n > 0) {
      wf = 0.5 * pressure_power(m, dt);
      cohesive_step(m, dt);
    }
    double pn1 = ramp(p0, pk, tau, T), v0 = m->vol;
    memcpy(m->cp0, m->cp, (size_t)m->ch.n * sizeof(double));
    memcpy(m->cv0, m->cv, (size_t)m->ch.n * sizeof(double));
    r2i2_mem_element_forces(m, pn1, fuse, dt);
    if (m->coh.n > 0)
      wf += 0.5 * pressure_power(m, dt);
    double dw = 0;
    for (int c = 0; c < m->ch.n; ++c) {
      double dwc = 0.5 * (m->cp0[c] + m->cp[c]) * (m->cv[c] - m->cv0[c]);
      m->cw[c] += dwc;
      dw += dwc;
    }
    /* one pressure everywhere: the single-chamber sum, as before chambers existed */
    if (m->coh.n > 0)
      m->work += wf;
    else
      m->work += m->any_iso ? dw : 0.5 * (pn + pn1) * (m->vol - v0);
    pn = pn1;
    m->pres = pn;
  }
  m->pres = pn;
  r2i2_mem_sum_energy(m);
  record(m, res, ratio);
  st->steps = n;
  st->increments = k - (st->converged ? 0 : 1);
  st->time = m->t;
  st->residual = res;
  st->energy_ratio = ratio;
  return 0;
}

double r2i2_mem_stable_step(const r2i2_mem *m) { return m->dt_stable; }
double r2i2_mem_step(const r2i2_mem *m) { return m->dt; }
double r2i2_mem_added_mass(const r2i2_mem *m) { return m->added_mass; }
int r2i2_mem_triangles(const r2i2_mem *m) { return m->ne; }
int r2i2_mem_hinges(const r2i2_mem *m) { return m->nh; }

void r2i2_mem_energy_get(const r2i2_mem *m, r2i2_mem_energy *e)
{
  e->pressure_work = m->work;
  e->strain_energy = m->u_m;
  e->bending_energy = m->u_b;
  e->contact_energy = m->u_c;
  e->kinetic_energy = m->ke;
  e->dissipated = m->diss;
  e->volume = m->vol;
  e->cohesive_energy = m->u_coh;
  e->cohesive_dissipated = m->d_coh;
}

int r2i2_mem_cohesive_strength(r2i2_mem *m, const double *gc, const double *smax)
{
  for (int q = 0; q < m->coh.n; ++q) {
    int i = m->coh.node[q];
    R2I2_CHECK(isfinite(gc[i]) && gc[i] >= 0 && isfinite(smax[i]) && smax[i] >= 0, R2I2_NUMERIC,
               "membrane: cohesive strength at node %d is G_c = %g J/m^2, sigma_max = %g Pa; expected finite and >= 0",
               i, gc[i], smax[i]);
    if (m->coh.gc[q] != gc[i] || m->coh.smax[q] != smax[i])
      m->coh_grew = 1; /* new strengths: the damage may move, the state is not known at rest */
    m->coh.gc[q] = gc[i];
    m->coh.smax[q] = smax[i];
  }
  return 0;
}

void r2i2_mem_set_quasi_static(r2i2_mem *m, int on) { m->quasi_static = on != 0; }

void r2i2_mem_cohesive_damage(const r2i2_mem *m, double *d)
{
  for (int i = 0; i < m->nn; ++i)
    d[i] = -1.0;
  for (int q = 0; q < m->coh.n; ++q)
    d[m->coh.node[q]] = m->coh.pt[q].damage;
}

int r2i2_mem_cohesive_pairs(const r2i2_mem *m) { return m->coh.n; }

int r2i2_mem_cohesive_open(const r2i2_mem *m)
{
  int k = 0;
  for (int j = 0; j < m->coh.nt; ++j)
    k += m->coh.open[j];
  return k;
}

void r2i2_mem_cohesive_cells(const r2i2_mem *m, double *cell)
{
  for (int t = 0; t < m->p.ntri; ++t)
    cell[t] = 0;
  for (int j = 0; j < m->coh.nt; ++j)
    cell[m->coh.tri[j]] = m->coh.open[j] ? 2.0 : 1.0;
}

void r2i2_mem_positions(const r2i2_mem *m, int sheet, double *xyz)
{
  const int *map = sheet == 0 ? m->top : m->bot;
  for (int i = 0; i < m->nn; ++i) {
    xyz[3 * i] = m->x[map[i]];
    xyz[3 * i + 1] = m->y[map[i]];
    xyz[3 * i + 2] = m->z[map[i]];
  }
}

void r2i2_mem_stresses(const r2i2_mem *m, int sheet, double *s1, double *s2, double *wrinkle)
{
  for (int t = 0; t < m->p.ntri; ++t) {
    int e = (sheet == 0 || m->single || m->ebot[t] < 0) ? t : m->ebot[t];
    double x[3][3], f[3][3] = {{0}}, b[3][2], sig[3];
    r2i2_mem_gather_x(m, &m->en[3 * e], 3, x);
    for (int a = 0; a < 3; ++a) {
      b[a][0] = m->eb[6 * e + 2 * a];
      b[a][1] = m->eb[6 * e + 2 * a + 1];
    }
    int state = 0;
    r2i2_mem_triangle(&m->law, x, b, m->ew[e], m->k, f, &state, NULL, sig);
    double sm = 0.5 * (sig[0] + sig[1]), sd = 0.5 * (sig[0] - sig[1]);
    double sr = sqrt(sd * sd + sig[2] * sig[2]);
    if (s1)
      s1[t] = sm + sr;
    if (s2)
      s2[t] = sm - sr;
    if (wrinkle)
      wrinkle[t] = m->law.tension_field ? state : (sm - sr < 0 ? 1.0 : 0.0);
  }
}

int r2i2_mem_history(const r2i2_mem *m, const double **rows)
{
  *rows = m->hist;
  return m->nhist;
}

/* ---------------------------------------------------------------- checkpoint state */

void r2i2_mem_set_hook(r2i2_mem *m, r2i2_mem_hook_fn hook, void *ctx)
{
  m->hook = hook;
  m->hook_ctx = ctx;
}

enum { STATE_HEAD = 24 };

/* cohesive seals (none in the fused path: the layout is unchanged there): per pair
 * damage, largest opening, G_c, sigma_max; then the dissipation and the moving flag */
static size_t coh_state_size(const r2i2_mem *m) { return m->coh.n > 0 ? 4 * (size_t)m->coh.n + 2 : 0; }

size_t r2i2_mem_state_size(const r2i2_mem *m)
{
  return STATE_HEAD + 6 * (size_t)m->ndof + HIST_COLS * (size_t)m->nhist + 3 * (size_t)m->ch.n + coh_state_size(m);
}

/* Layout (doubles): ndof, ne, nh, nhist, hist_every, step_count, t, pres, ke, u_m, u_b,
 * u_c, vol, work, diss, in_relax, p0 (start of the load path), p, tau, ke_prev, n,
 * contact, load increment, pseudo-time in the relaxation; then x y z vx vy vz, the
 * history rows, and per chamber its state (fed/gas/empty), gas amount and work; with
 * cohesive seals then per pair damage, largest opening, G_c, sigma_max, and D_coh and the
 * damage-moving flag. in_relax = 1 when taken from the hook (inside a relaxation). */
void r2i2_mem_state_get(const r2i2_mem *m, int in_relax, double *b)
{
  const double head[STATE_HEAD] = {m->ndof, m->ne, m->nh, m->nhist, m->hist_every, (double)m->step_count,
                                   m->t, m->pres, m->ke, m->u_m, m->u_b, m->u_c, m->vol, m->work, m->diss,
                                   in_relax, m->rx_p0, m->rx_p, m->rx_tau, m->rx_ke_prev, (double)m->rx_n,
                                   m->contact, m->rx_inc, m->rx_el};
  memcpy(b, head, sizeof head);
  size_t nd = (size_t)m->ndof;
  const double *arr[6] = {m->x, m->y, m->z, m->vx, m->vy, m->vz};
  for (int k = 0; k < 6; ++k) /* in the plain dof order (dcan): the curve order stays inside */
    for (size_t d = 0; d < nd; ++d)
      b[STATE_HEAD + k * nd + (size_t)m->dcan[d]] = arr[k][d];
  memcpy(b + STATE_HEAD + 6 * nd, m->hist, HIST_COLS * (size_t)m->nhist * sizeof(double));
  double *cb = b + STATE_HEAD + 6 * nd + HIST_COLS * (size_t)m->nhist;
  for (int c = 0; c < m->ch.n; ++c) {
    cb[3 * c] = m->ciso[c];
    cb[3 * c + 1] = m->cgas[c];
    cb[3 * c + 2] = m->cw[c];
  }
  if (m->coh.n > 0) {
    double *kb = cb + 3 * (size_t)m->ch.n;
    for (int q = 0; q < m->coh.n; ++q) {
      kb[4 * q] = m->coh.pt[q].damage;
      kb[4 * q + 1] = m->coh.pt[q].opening_max;
      kb[4 * q + 2] = m->coh.gc[q];
      kb[4 * q + 3] = m->coh.smax[q];
    }
    kb[4 * (size_t)m->coh.n] = m->d_coh;
    kb[4 * (size_t)m->coh.n + 1] = m->coh_grew;
  }
}

int r2i2_mem_state_set(r2i2_mem *m, const double *b, size_t n)
{
  R2I2_CHECK(n >= STATE_HEAD && b[0] == m->ndof && b[1] == m->ne && b[2] == m->nh && b[3] >= 0 &&
                 b[3] <= HIST_CAP && b[4] >= 1 &&
                 n == STATE_HEAD + 6 * (size_t)m->ndof + HIST_COLS * (size_t)b[3] + 3 * (size_t)m->ch.n +
                          coh_state_size(m),
             R2I2_CASE,
             "membrane checkpoint: it holds %.0f dofs, %.0f elements and %.0f hinges (%zu values), the solver has "
             "%d, %d and %d: the checkpoint is of another mesh or seal pattern",
             n >= 3 ? b[0] : -1.0, n >= 3 ? b[1] : -1.0, n >= 3 ? b[2] : -1.0, n, m->ndof, m->ne, m->nh);
  m->nhist = (int)b[3];
  m->hist_every = (int)b[4];
  m->step_count = (long)b[5];
  m->t = b[6];
  m->pres = b[7];
  m->ke = b[8];
  m->u_m = b[9];
  m->u_b = b[10];
  m->u_c = b[11];
  m->vol = b[12];
  m->work = b[13];
  m->diss = b[14];
  m->resume = b[15] != 0;
  m->rx_p0 = b[16];
  m->rx_p = b[17];
  m->rx_tau = b[18];
  m->rx_ke_prev = b[19];
  m->rx_n = (long)b[20];
  m->contact = b[21] != 0;
  m->rx_inc = (int)b[22];
  m->rx_el = b[23];
  size_t nd = (size_t)m->ndof;
  double *arr[6] = {m->x, m->y, m->z, m->vx, m->vy, m->vz};
  for (int k = 0; k < 6; ++k)
    for (size_t d = 0; d < nd; ++d)
      arr[k][d] = b[STATE_HEAD + k * nd + (size_t)m->dcan[d]];
  memcpy(m->hist, b + STATE_HEAD + 6 * nd, HIST_COLS * (size_t)m->nhist * sizeof(double));
  const double *cb = b + STATE_HEAD + 6 * nd + HIST_COLS * (size_t)m->nhist;
  for (int c = 0; c < m->ch.n; ++c) /* empty pockets are fixed when the solver is built */
    R2I2_CHECK((cb[3 * c] == CH_EMPTY) == (m->ciso[c] == CH_EMPTY), R2I2_CASE,
               "membrane checkpoint: chamber %d is %s in the checkpoint but not in the solver", c,
               cb[3 * c] == CH_EMPTY ? "an empty pocket" : "gas-filled or fed");
  m->any_iso = 0;
  for (int c = 0; c < m->ch.n; ++c) {
    m->ciso[c] = (unsigned char)cb[3 * c];
    m->cgas[c] = cb[3 * c + 1];
    m->cw[c] = cb[3 * c + 2];
    m->any_iso |= m->ciso[c] == CH_GAS;
  }
  if (m->coh.n > 0) {
    const double *kb = cb + 3 * (size_t)m->ch.n;
    for (int q = 0; q < m->coh.n; ++q) {
      m->coh.pt[q].damage = kb[4 * q];
      m->coh.pt[q].opening_max = kb[4 * q + 1];
      m->coh.gc[q] = kb[4 * q + 2];
      m->coh.smax[q] = kb[4 * q + 3];
    }
    m->d_coh = kb[4 * (size_t)m->coh.n];
    m->coh_grew = kb[4 * (size_t)m->coh.n + 1] != 0;
    /* the open triangles follow from the damage: close all, then apply the rule */
    for (int j = 0; j < m->coh.nt; ++j)
      if (m->coh.open[j]) {
        m->coh.open[j] = 0;
        int es[2] = {m->coh.etop[j], m->coh.ebot[j]};
        for (int s2 = 0; s2 < 2; ++s2)
          m->ep[es[s2]] = m->pe[m->ek[es[s2]]].pres = 0;
      }
    int k = r2i2_coh_open(&m->coh, m->p.tri, m->coh_new);
    for (int i = 0; i < k; ++i) {
      int j = m->coh_new[i], es[2] = {m->coh.etop[j], m->coh.ebot[j]};
      for (int s2 = 0; s2 < 2; ++s2)
        m->ep[es[s2]] = m->pe[m->ek[es[s2]]].pres = 1;
    }
  }
  r2i2_mem_element_forces(m, m->pres, 0, 0.0); /* energies and volume of the restored positions */
  return 0;
}
