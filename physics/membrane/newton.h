/* r2i2 membrane — the quasi-static solver: the equilibrium of the two sheets as a
 * stationary point of one energy, found by Newton's method with CHOLMOD, followed along
 * the slow-loading path by continuation in pressure, and certified a stable minimum (or
 * not) by the inertia and the lowest eigenvalue of its Hessian.
 *
 *   Pi(x) = U_membrane + U_bending - sum_c p_c V_c
 *
 * over the model model.c builds (elements, hinges, chambers), at positive pressures. The
 * explicit solver's force is -grad Pi; hessian.h has the second derivatives.
 * Free devices are held by six constraints that remove the rigid motions only (one node
 * fixed, a second kept on the line through it, a third in the plane). Not covered (a
 * clear R2I2_CASE error): vacuum (contact), cohesive seal pairs and chambers holding trapped gas.
 * docs/membrane.md, "Quasi-static solver", has the method and its verification. */
#ifndef R2I2_PHYSICS_MEMBRANE_NEWTON_H
#define R2I2_PHYSICS_MEMBRANE_NEWTON_H

#include "mesh/mesh.h"
#include "physics/membrane/solver.h"

typedef struct {
  double residual_tol;     /* |grad Pi|_2 / (|p| A) at the target pressure (A: pressurised area) */
  double path_tol;         /* the same on the way there (the load levels only carry the path) */
  int max_iterations;      /* Newton iterations of a branch-switch try; a load step is cut
                              after twice as many, the first step from rest after five times */
  double first_fraction;   /* first load step from rest, as a fraction of the target pressure */
  int max_load_steps;      /* load steps at most (accepted and cut) */
  int max_total_iterations; /* Newton iterations at most over the whole path */
  double max_growth;       /* largest ratio between successive load levels from rest */
  int eigen_iterations;    /* inverse iterations for the lowest eigenvalue (0: inertia only) */
  /* progress notes for run.log (NULL: none): a complete sentence each */
  void (*note)(void *ctx, const char *msg);
  void *note_ctx;
} r2i2_mem_newton_settings;

void r2i2_mem_newton_settings_default(r2i2_mem_newton_settings *s);

#define R2I2_NEWTON_PATH_MAX 256

typedef struct {
  int converged;           /* the target pressure's equilibrium within residual_tol */
  int stable;              /* its Hessian is positive definite (LL^T without a shift) */
  double lambda_min;       /* the Hessian's lowest eigenvalue there, N/m (NAN: not computed) */
  double lambda_scale;     /* its mean diagonal, N/m: lambda_min / lambda_scale is the relative margin */
  double residual;         /* |grad Pi|_2 / (|p| A) */
  double energy;           /* Pi at the end, J */
  int iterations;          /* Newton iterations, all load steps */
  int factorizations;      /* numeric factorisations (shifted tries included) */
  int load_steps;          /* accepted load steps */
  int cut_steps;           /* load steps cut (Newton did not converge in max_iterations) */
  int bifurcations;        /* equilibria on the path found unstable, left along the critical mode */
  double p_bifurcation;    /* the first of them, Pa (NAN: none) */
  double t_assembly, t_factor, t_solve, t_eigen, t_total; /* wall s */
  double factor_nnz;       /* entries of L */
  int unknowns;            /* free coordinates */
  int path_n;              /* accepted load levels recorded (at most R2I2_NEWTON_PATH_MAX) */
  double path_p[R2I2_NEWTON_PATH_MAX], path_v[R2I2_NEWTON_PATH_MAX]; /* their pressure (Pa), volume (m^3) */
} r2i2_mem_newton_status;

typedef struct r2i2_mem_newton r2i2_mem_newton;

/* Builds the sparsity pattern and the CHOLMOD analysis for the model of m (kept by
 * reference: m must outlive the solver and keep its seal pattern). */
int r2i2_mem_newton_create(r2i2_mem *m, r2i2_mem_newton **q);
void r2i2_mem_newton_destroy(r2i2_mem_newton **q);

/* From the current positions and pressure of m to the equilibrium at pressure p along
 * the load path; writes the positions (velocities zero), energies, volumes and the
 * pressure work into m. A load step that Newton cannot finish is cut; when the cuts run
 * out the solve stops with R2I2_NUMERIC naming the pressure reached, and m keeps the last
 * equilibrium. Not converged or not stable are statuses, not errors. */
int r2i2_mem_newton_solve(r2i2_mem_newton *q, double p, const r2i2_mem_newton_settings *set,
                          r2i2_mem_newton_status *st);

/* Nested iteration: the shape of from (a model of the same layout and seals on another
 * mesh, from_mesh its planar mesh) given to `to`: each planar node takes the linear
 * interpolant of from's top and bottom sheets at its flat position (the nearest point of
 * from's mesh for a node just outside it; a fused node the mean of the two sheets, a
 * clamped one its rest position);
 * velocities zero; the pressure, the pressure work and the dissipation become from's. */
int r2i2_mem_take_shape(r2i2_mem *to, const r2i2_mem *from, const r2i2_mesh *from_mesh);
/* A change of seal pattern in a running scene: `to` (the same mesh, the new pattern) goes
 * on from the state of `from` (r2i2_mem_take_shape): a released seal unzips into the
 * present shape, a formed one zips the sheets where they lie pressed together. The
 * energy the change lets go (the stored and kinetic energy of from less that of to at the
 * same positions: a released seal's laminate stiffness, the velocities set to zero,
 * from's cohesive dissipation) counts as dissipated, so that the work balance holds
 * across it. A seal cannot form between sheets held apart: when a node to fuses has its
 * two sheets more than zip_gap (m) apart in from, nothing is taken and the return is 0;
 * 1 when the state was taken; *gap is the widest such distance either way. */
int r2i2_mem_take_state(r2i2_mem *to, const r2i2_mem *from, const r2i2_mesh *from_mesh, double zip_gap,
                        double *gap);
/* 1 while m is as built: no pressure applied, no step taken, no work done. */
int r2i2_mem_at_rest_flat(const r2i2_mem *m);
/* 1 when the pressure m last held is positive (the sheets inflated). */
int r2i2_mem_inflated(const r2i2_mem *m);
/* The pressure m last held, Pa (gauge). */
double r2i2_mem_held_pressure(const r2i2_mem *m);

/* The stability of the current state of m at pressure p (e.g. the explicit solver's
 * equilibrium): the Hessian assembled there, factored without a shift (positive
 * definite: stable), the lowest eigenvalue by eigen_iterations inverse iterations, the
 * residual |grad Pi| / (p A). Positions are not changed; st->converged stays 0 (nothing
 * was solved: the residual says how near an equilibrium the state is). */
int r2i2_mem_newton_certify(r2i2_mem_newton *q, double p, int eigen_iterations, r2i2_mem_newton_status *st);

/* The energy Pi, its gradient (3 ndof, fixed coordinates zero) at the current positions
 * of m and pressure p (for tests: the assembled gradient against the explicit force). */
int r2i2_mem_newton_gradient(r2i2_mem_newton *q, double p, double *grad, double *energy);

/* For tests: the largest difference between H v and the central difference of the
 * gradient along a fixed pseudo-random direction v (step h, m), relative to |H v|. */
double r2i2_mem_newton_hessian_error(r2i2_mem_newton *q, double p, double h);

#endif
