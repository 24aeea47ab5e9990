/* r2i2 electrothermal — the model's inside, shared by the files of this folder only. */
#ifndef R2I2_ELECTROTHERMAL_PRIVATE_H
#define R2I2_ELECTROTHERMAL_PRIVATE_H

#include <stdint.h>

#include "physics/electrothermal/electrothermal.h"
#include "la/spd.h"

#define ET_STEFAN_BOLTZMANN 5.670374419e-8 /* W/m^2/K^4, CODATA 2018 (exact) */
#define ET_RUNAWAY_TEMPERATURE 1000.0      /* K: the limit when the sheet card gives no max_temperature */
#define ET_GRAVITY 9.80665                  /* m/s^2, standard gravity */
#define ET_NATURAL_C_UP 0.54               /* Nu = C Ra^(1/4), heated plate facing up (Incropera eq. 9.30) */
#define ET_NATURAL_C_DOWN 0.27             /* heated plate facing down (Incropera eq. 9.32) */
#define ET_NATURAL_RA_MIN 1e4              /* laminar range of both correlations */
#define ET_NATURAL_RA_MAX 1e7
#define ET_NATURAL_DT0 0.1                 /* K: |dT|^(1/4) regularised below this (convection.c) */
#define ET_CONTACT_CONDUCTANCE 1e6         /* W/m^2/K, pressed sheets (assumed; 1/600 of h/k of a sheet) */
enum { ET_NENERGY = 4 };                   /* input, convection, radiation, edge (J) */
/* roots the integrators watch: 0 the stage's event, 1 the hottest point crossing the flow
 * onset (heat_up_time / cool_down_time) */
enum { ET_NROOTS = 2 };

/* P1 geometry of the mesh triangles. */
typedef struct {
  double *area;       /* ntri, m^2 */
  double *gx, *gy;    /* 3 ntri: shape-function gradients, 1/m */
} et_geometry;

/* The current problem on one heater: P1 on its triangles, or P2 (the heat's order 2:
 * the potential on the same vertex and edge-middle dofs as the temperature). */
typedef struct {
  int nn, ne, nfree, nnz;
  int npe, nq;        /* potential dofs per triangle (3 | 6); conductances per triangle (1 | 6 quadrature points) */
  int *node;          /* nn: heat dof (mesh node, or P2 edge dof) of each heater dof */
  int *local;         /* heat dofs (et->nd): heater dof index, or -1 */
  int *edof;          /* npe ne: the triangles' heater dofs, in the order of et->tdof */
  int *elem;          /* ne: mesh triangles of the heater */
  int *dof;           /* nn: free unknown, or -1 on an electrode */
  double *bc;         /* nn: Dirichlet value at unit voltage (1 positive, 0 negative) */
  int *positive;      /* nn: 1 on a positive electrode dof */
  int *emap;          /* npe^2 ne: index into the SPD values of (i, j), or -1 */
  r2i2_la_spd *spd;
  double *rhs, *x, *phi;
  double *sigma;      /* nq ne: the conductance used in the last solve, S per square (P2: at the
                       * quadrature points of et_p2_rule) */
  double *q_unit;     /* ne: Joule heat per area at 1 V, the element's mean, W/m^2 */
  double *pw;         /* 6 ne, P2: the element's Joule heat per unit q_unit on its dofs, int q phi_a / q_unit (sum A) */
  double r_unit;      /* ohm at the last solve */
  double r_squares;   /* R / R_s at uniform sigma: the number of squares */
  double joule_unit;  /* sum q_unit A at the last solve, W at 1 V */
  /* card values */
  double rs0, tcr, t_ref;
  /* present drive */
  double voltage, current, power;
} et_heater;

/* Coefficients of the laminate per triangle for one contact state. */
typedef struct {
  double *cap;        /* J/m^2/K */
  double *cond;       /* W/K (in-plane sheet conductance) */
  double *expose;     /* 2 ntri: 1 when the top (2t) / bottom (2t + 1) face is exposed to air */
  double *emis;       /* sum of the emissivities of the exposed faces */
} et_coeffs;

typedef struct et_cvode et_cvode;
typedef struct et_ida et_ida;

typedef struct {
  int n;
  double x[R2I2_TABLE_MAX], y[R2I2_TABLE_MAX];
} et_table;

/* Face convection: constant h per face, or natural (convection.c). */
typedef struct {
  int natural[2];             /* top, bottom */
  double h[2];                /* constant coefficients, W/m^2/K */
  double area, perimeter;     /* of the outline (all mesh triangles, outline edges), m^2, m */
  double length;              /* characteristic length A / P, m */
  et_table air[4];            /* k, mu, rho, Pr against temperature */
} et_convection;

struct r2i2_et {
  const r2i2_case *c;
  const r2i2_mesh *m;
  r2i2_log *log;
  r2i2_fidelity fidelity;
  int nnodes, ntri, nh;
  /* through the thickness: 1 level (sheet, lumped) or, for layered, 2 N + 2 levels with
   * N = solver.electrothermal.layers cells per sheet: 0 the top face, N the top sheet's
   * inner face, N + 1 the bottom sheet's inner face, 2 N + 1 the bottom face */
  int levels, ncell;
  double h_contact;           /* W/m^2/K between the inner faces when in contact */
  double *gv;                 /* nnodes (levels - 1): conductance from level l to l + 1, W/K */
  double *pa, *pm, *pc;       /* layered preconditioner: sub-diagonal, 1/pivot, scaled super */
  et_geometry g;
  et_heater *heaters;
  double t_amb, t_flow;
  double t_limit;             /* K: the run stops above it (sheet card max_temperature) */
  char t_limit_source[280];   /* its source, for the message */
  double h_edge, thickness;   /* edge convection and laminate thickness */
  double *edge_len;           /* nnodes: half the outline edge length at each node, m */
  /* the sheet model: CSR conductance on the node adjacency */
  int *rowptr, *colind, *diag;/* nnodes+1, nnz, nnodes */
  int *kmap;                  /* npe^2 ntri: CSR index of (i, j) */
  /* heat elements (`sheet`): order 1 (P1, the mesh nodes) or 2 (P2: the mesh nodes, then a
   * dof at every edge's middle); the other fidelities are P1 */
  int order, npe;             /* order, dofs per triangle (3 or 6) */
  int nd;                     /* heat dofs per level: nnodes (P1) or nnodes + nedge (P2) */
  int *tdof;                  /* npe ntri: the triangles' dofs (vertices, then edges (v_k, v_k+1)) */
  int nedge, *edge_v;         /* P2: edges and their end nodes (sorted (min, max)) */
  double *kval;               /* levels x nnz, W/K */
  /* `sheet`: consistent (Galerkin) matrices on the same CSR pattern: capacity J/K, the
   * exposed top and bottom face areas m^2 (2 nnz), radiation sigma_SB eps area W/K^4 and
   * edge convection W/K; face losses use the group form sum_j A_ij g(T_j) */
  double *mval, *fval, *rval, *eval;
  double *jval;               /* nnz: work array for the Jacobian values */
  double *gnode;              /* 4 nnodes: g_top, g_bottom and their derivatives at the nodes */
  int noe;                    /* outline edges */
  int *oe;                    /* 2 noe: their end nodes */
  double *oelen;              /* noe: their lengths, m */
  r2i2_la_spd *mass_spd;         /* the consistent capacity, for y'(t0) at stage starts */
  double energy_prev[ET_NENERGY]; /* energy integrals of the finished stages (the state holds the present stage's) */
  double cross_up, cross_down;/* the present stage's first rise / fall of the hottest point through the flow onset */
  et_ida *ida;                /* `sheet`: the implicit integrator (cv for the others) */
  double *yp;                 /* neq: y' at a stage start */
  double *rwork;              /* neq: residual work */
  long steady_iterations;     /* Newton iterations of steady solves */
  double steady_rate[ET_NENERGY]; /* W: the energy rates at the steady state of an until: steady stage */
  long stat_prev[3];          /* integrator steps, residual and Jacobian evaluations of the finished
                               * stages (a restart zeroes the integrator's own counters) */
  long resolves_stage0;       /* current solves at the present stage's start */
  /* per node and level (node-major, node * levels + level): J/K, W/K, W/K^4, W/K, W */
  double *cap, *grad, *gedge, *src;
  double *aface;              /* 2 per node and level: exposed top / bottom face area, m^2 */
  et_convection conv;
  double sigma_tol;           /* re-solve the current when an element's sigma moved this much */
  double ctot;                /* J/K: the laminate's heat capacity (the energies' atol per K) */
  double tol_now[3];          /* rtol, atol, max_step the integrator holds (each stage may set its own) */
  et_coeffs coef;
  double *tel;                /* ntri: element mean temperatures for sigma */
  /* the lumped model */
  double *lc, *lh_rad;        /* nh: C (J/K), linearised radiative H (W/K) */
  double *la;                 /* 2 nh: exposed top / bottom face area of each heater, m^2 */
  /* state */
  int neq;                    /* unknowns of the integrator (temperatures + energies) */
  double *y;                  /* neq: temperatures (node or heater) then energies */
  double *temperature;        /* nnodes, K */
  double *joule;              /* ntri, W/m^2 */
  double stored_stage0;       /* stored heat (C T summed) at the current stage start */
  double stored_prev;         /* stored-heat change of finished stages */
  int stage;                  /* the stage begun, -1 none */
  double t;                   /* where the last advance ended */
  int event_fired;             /* the stage's event ended the last advance */
  double threshold;           /* the stage's event temperature, K (0: none) */
  int event_rising;           /* 1: until hot (max T rises through it), 0: falls */
  int defer_set;              /* until: set belongs to the seal physics (it runs too) */
  double t_sample;            /* next sample time */
  double t_last_sample;       /* last sample time emitted (-inf: none) */
  long resolves;              /* current re-solves for sigma(T) */
  double *ys;                 /* neq: state at a sample time */
  r2i2_la_spd *steady_spd;       /* Newton matrix of the steady solve (built on first use) */
  int *steady_map;            /* its values: index into the CSR conductance */
  int steady_nnz;
  int steady_factored;        /* the steady matrix's values are those of its factor */
  et_cvode *cv;
  r2i2_et_sample_fn sample;
  void *sample_ctx;
  double sample_interval;
};

/* geometry and current (current.c) */
int et_geometry_build(const r2i2_mesh *m, et_geometry *g);
void et_geometry_free(et_geometry *g);
int et_heater_build(r2i2_et *et, int h);
void et_heater_free(et_heater *H);
/* Conductances from the element temperatures tel (NULL: reference temperature). */
void et_heater_sigma(et_heater *H, const double *tel, double *max_change);
/* P2: the conductances sigma(T) at the quadrature points of the quadratic field y. */
void et_heater_sigma_p2(et_heater *H, const r2i2_et *et, const double *y);
/* The 6-point degree-4 triangle rule: barycentrics L and weights W (sum 1). */
void et_p2_rule(double L[6][3], double W[6]);
/* P2 shape functions at barycentrics l of a triangle with P1 gradients (gx, gy): values
 * phi, gradients (dx, dy); vertices 0..2, then 3 + k on the edge (v_k, v_k+1). */
static inline void et_p2_shape(const double l[3], const double *gx, const double *gy, double phi[6], double dx[6],
                               double dy[6])
{
  for (int k = 0; k < 3; ++k) {
    int k1 = (k + 1) % 3;
    phi[k] = l[k] * (2 * l[k] - 1);
    dx[k] = (4 * l[k] - 1) * gx[k];
    dy[k] = (4 * l[k] - 1) * gy[k];
    phi[3 + k] = 4 * l[k] * l[k1];
    dx[3 + k] = 4 * (l[k] * gx[k1] + l[k1] * gx[k]);
    dy[3 + k] = 4 * (l[k] * gy[k1] + l[k1] * gy[k]);
  }
}
int et_heater_solve(r2i2_et *et, int h);
/* Voltage, current and power for a drive at the last solve's resistance. */
void et_heater_drive(et_heater *H, const r2i2_drive *d);

/* heat (heat.c) */
/* The heat dofs of `order` (1 | 2) on the mesh: tdof, nd, the P2 edges. */
int et_dofs_build(r2i2_et *et, int order);
int et_sheet_build(r2i2_et *et);
void et_sheet_free(r2i2_et *et);
/* Coefficients and nodal sums for a stage's contact state. */
void et_sheet_coefficients(r2i2_et *et, int stage);
/* Nodal Joule sources and the cell field from the heaters' present drives. */
void et_sources(r2i2_et *et);
/* Element means of the temperatures of level `level` into tel. */
void et_element_temperatures(r2i2_et *et, const double *T, int level);
/* The level a heater lies on (its face of the laminate). */
int et_heater_level(const r2i2_et *et, int h);
void et_lumped_constants(r2i2_et *et);
/* Right-hand side and Jacobian for the integrator; CSR pattern of the Jacobian. */
int et_rhs(double t, const double *y, double *ydot, void *user);
int et_jac(double t, const double *y, int64_t *rowptr, int64_t *colind, double *val, void *user);
int et_jac_nnz(const r2i2_et *et);
/* `sheet`: residual C y' - f(y) (energy rows y'_e - rate_e) and its Jacobian dF/dy + cj C. */
int et_res(double t, const double *y, const double *yp, double *r, void *user);
int et_resjac(double t, double cj, const double *y, int64_t *rowptr, int64_t *colind, double *val, void *user);
/* The Jacobian values (CSR of the node adjacency) of -f + cj C at y into jval; symmetric
 * 1: the derivatives of the face losses averaged over each pair (the steady Newton
 * matrix, SPD for CHOLMOD). */
void et_sheet_jacobian(r2i2_et *et, double cj, const double *y, int symmetric);
/* The Joule source at the temperatures of y (the current re-solved when sigma depends on T). */
int et_current_at(r2i2_et *et, const double *y);
/* layered: the through-thickness columns of I - gamma J, factored (Thomas) per node */
int et_psetup(double t, const double *y, double gamma, void *user);
int et_psolve(const double *r, double *z, void *user);
double et_max_temperature(const r2i2_et *et, const double *y, int *where);
/* Stored heat sum C (T - T_amb) of a state, J. */
double et_stored(const r2i2_et *et, const double *y);
/* Node temperatures from the state. */
void et_temperature_from_state(r2i2_et *et, const double *y);

/* face convection (convection.c) */
int et_convection_setup(r2i2_et *et);
/* h of face 0 (top) / 1 (bottom) at surface temperature T with air at ta, W/m^2/K, and
 * dh/dT; *ra (may be NULL) the Rayleigh number (0 for a constant face). */
double et_face_h(const et_convection *cv, int face, double T, double ta, double *dh, double *ra);
/* Face convection loss of dof d at temperature T, W, and its derivative dq/dT, W/K. */
double et_conv_loss(const r2i2_et *et, int d, double T, double *dq);
/* The same for lumped heater h. */
double et_lumped_conv(const r2i2_et *et, int h, double T, double *dq);

/* the integrator (cvode.c): CVODE BDF with KLU on the analytic sparse Jacobian */
typedef int (*et_rhs_fn)(double t, const double *y, double *ydot, void *user);
typedef int (*et_jac_fn)(double t, const double *y, int64_t *rowptr, int64_t *colind, double *val, void *user);
typedef int (*et_root_fn)(double t, const double *y, double *g, void *user);
/* Preconditioner for the iterative path: set up P ~ I - gamma J at y, solve P z = r. */
typedef int (*et_psetup_fn)(double t, const double *y, double gamma, void *user);
typedef int (*et_psolve_fn)(const double *r, double *z, void *user);
/* With j: KLU on the analytic Jacobian. With psetup/psolve (j NULL): GMRES with that
 * left preconditioner and CVODE's difference-quotient Jacobian-vector products. */
int et_cvode_create(int n, int nnz, int ntemps, double rtol, double atol_t, double atol_e,
                    double max_step, et_rhs_fn f, et_jac_fn j, et_psetup_fn psetup, et_psolve_fn psolve,
                    void *user, et_cvode **cv);
void et_cvode_destroy(et_cvode **cv);
/* New tolerances and max_step (a stage's own solver settings), kept until the next call. */
int et_cvode_tolerances(et_cvode *cv, int ntemps, double rtol, double atol_t, double atol_e, double max_step);
/* Restart at t0 from y0 with stop time t_stop and nroots roots of g (NULL: none). */
int et_cvode_restart(et_cvode *cv, double t0, const double *y0, double t_stop, et_root_fn g, int nroots);
int et_cvode_stop_time(et_cvode *cv, double t_stop);
/* One internal step towards t_stop: *t reached; roots[ET_NROOTS] +-1 for each root that
 * stopped it (its direction), 0 otherwise. */
int et_cvode_step(et_cvode *cv, double t_stop, double *t, int *roots);
/* State at a time inside the last step (dense output), into y. */
int et_cvode_state_at(et_cvode *cv, double t, double *y);
/* Present state (after the last step). */
const double *et_cvode_state(const et_cvode *cv);
void et_cvode_stats(const et_cvode *cv, long *steps, long *rhs_evals, long *jac_evals);
/* The model's integrator (IDA or CVODE) counts since it was created / in the present stage. */
void et_integrator_stats(const r2i2_et *et, long *steps, long *res_evals, long *jac_evals);
void et_integrator_stage_stats(const r2i2_et *et, long *steps, long *res_evals, long *jac_evals);

/* the `sheet` integrator (ida.c): IDA BDF on C T' = f(T) with KLU on dF/dy + c_j dF/dy' */
typedef int (*et_res_fn)(double t, const double *y, const double *yp, double *r, void *user);
typedef int (*et_resjac_fn)(double t, double cj, const double *y, int64_t *rowptr, int64_t *colind, double *val,
                            void *user);
int et_ida_create(int n, int nnz, int ntemps, double rtol, double atol_t, double atol_e, double max_step,
                  et_res_fn res, et_resjac_fn jac, void *user, et_ida **ida);
void et_ida_destroy(et_ida **ida);
int et_ida_tolerances(et_ida *s, int ntemps, double rtol, double atol_t, double atol_e, double max_step);
/* Restart at t0 from a consistent (y0, yp0) with stop time t_stop and nroots roots of g. */
int et_ida_restart(et_ida *s, double t0, const double *y0, const double *yp0, double t_stop, et_root_fn g,
                   int nroots);
int et_ida_stop_time(et_ida *s, double t_stop);
int et_ida_step(et_ida *s, double t_stop, double *t, int *roots);
int et_ida_state_at(et_ida *s, double t, double *y);
const double *et_ida_state(const et_ida *s);
void et_ida_stats(const et_ida *s, long *steps, long *res_evals, long *jac_evals);

/* probes (probe.c): the node field T at (px, py) in triangle tri, from a quadratic fitted
 * to the nodes of the patch around the triangle (exact for quadratics); with P2 heat
 * elements the state's own quadratic field (T unused). */
double et_point_value(const r2i2_et *et, const double *T, int tri, double px, double py);
/* The temperature field as the model holds it at the point with barycentric coordinates
 * bary in triangle tri: linear in the node temperatures T (P1), or the quadratic field of
 * the state y (P2 heat elements): what the named probes report (no patch recovery, so a P1
 * value is the one fields.h5 interpolates to). */
double et_field_value(const r2i2_et *et, const double *y, const double *T, int tri, const double bary[3]);

/* Sort (i, j) pairs (row-major, or column-major for CSC) and drop repeats in place;
 * returns the number left. */
int et_sort_unique_pairs(int *pairs, int np, int column_major);

#endif
