/* r2i2 membrane — the quasi-static solver's model of the energy (private to
 * physics/membrane/): the Hessian's pattern and CHOLMOD factor, the rigid-motion
 * constraints, and the energy with its gradient and Hessian (newton_model.c), which the
 * load path (newton.c) drives. */
#ifndef R2I2_PHYSICS_MEMBRANE_NEWTON_PRIVATE_H
#define R2I2_PHYSICS_MEMBRANE_NEWTON_PRIVATE_H

#include <math.h>
#include <time.h>

#include "la/spd.h"
#include "physics/membrane/mem_private.h"
#include "physics/membrane/newton.h"

struct r2i2_mem_newton {
  r2i2_mem *m;
  int nd, n;                   /* model dofs (nodes), coordinates 3 nd */
  unsigned char *fixed;        /* n: 1 = held (clamped, or a rigid-motion constraint) */
  int *lowp, *lowi;            /* node j's neighbours i < j: lowi[lowp[j] .. lowp[j+1]-1], sorted */
  int *colp, *rowi;            /* the Hessian's upper triangle, compressed columns */
  int *diag;                   /* n: where each diagonal entry is */
  int *erank, *hrank;          /* per item pair (a < b): rank of the lower node among the upper's */
  int nnz;
  double *hv;                  /* nnz: the assembled Hessian (upper triangle) */
  double *lap;                 /* nnz: the stiffness of a unit isotropic tension on the flat sheets (the shift) */
  double tref;                 /* N/m: the tension scale of the shift at the current level */
  double *x, *xs, *xt, *g, *d, *gv, *t, *v, *w, *tan;  /* n each; tan: dx/dp at the last equilibrium */
  double area;                 /* reference area under pressure, m^2 */
  double dscale;               /* mean |diagonal| of the last assembly, N/m */
  double vol;                  /* volume under pressure at the last evaluation, m^3 */
  r2i2_la_spd *spd;
  double tau;                  /* the last Newton shift */
};

/* Newton's modified Hessian: H + tau tref times the tension matrix; or, for the
 * eigenvalue, H + tau dscale on the diagonal (the same eigenvectors as H). */
enum { R2I2_NEWTON_SHIFT_TENSION, R2I2_NEWTON_SHIFT_UNIFORM };

/* Pi at coordinates x and pressure p; with g (and vals) also its gradient (and Hessian);
 * q->gv gets grad V of the pressurised volume when g is given. NAN for a degenerate state. */
double r2i2_mem_newton_energy(r2i2_mem_newton *q, const double *x, double p, double *g, double *vals);
/* y = H x with the assembled Hessian q->hv */
void r2i2_mem_newton_hess_mult(const r2i2_mem_newton *q, const double *x, double *y);
/* Factor the shifted Hessian; *posdef 0 when it is not positive definite. */
int r2i2_mem_newton_factor(r2i2_mem_newton *q, double tau, int kind, int *posdef, r2i2_mem_newton_status *st);
/* x = F^-1 b with the last factor, fixed coordinates zero */
int r2i2_mem_newton_apply_inverse(r2i2_mem_newton *q, const double *b, double *x, r2i2_mem_newton_status *st);
/* v (n long) = a deterministic pseudo-random vector in [-1/2, 1/2) on the free
 * coordinates, 0 on the fixed ones. */
void r2i2_mem_newton_random_free(const r2i2_mem_newton *q, unsigned long seed, double *v);
/* The lowest eigenvalue of H and its eigenvector (q->v) by inverse iteration with the
 * last factor. */
int r2i2_mem_newton_lowest_eigen(r2i2_mem_newton *q, int iters, double *lambda, r2i2_mem_newton_status *st);

static inline double r2i2_newton_clock(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double r2i2_newton_norm2(const double *a, int n)
{
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += a[i] * a[i];
  return sqrt(s);
}

static inline double r2i2_newton_dot(const double *a, const double *b, int n)
{
  double s = 0;
  for (int i = 0; i < n; ++i)
    s += a[i] * b[i];
  return s;
}

#endif
