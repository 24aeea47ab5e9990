/* r2i2 membrane — the model both solvers work on (private to physics/membrane/): the
 * dofs of the two sheets, the elements, hinges, chambers, contact pairs and cohesive
 * pairs that model.c builds from an r2i2_mem_problem, and the explicit solver's state.
 * forces.c has the force pass over the model, explicit.c the explicit solver (solver.h);
 * the quasi-static solver (newton.c) reads the model and writes the positions. */
#ifndef R2I2_PHYSICS_MEMBRANE_MEM_PRIVATE_H
#define R2I2_PHYSICS_MEMBRANE_MEM_PRIVATE_H

#include <stddef.h>

#include "physics/membrane/chambers.h"
#include "physics/membrane/cohesive.h"
#include "physics/membrane/kernels.h"
#include "physics/membrane/solver.h"

enum { HIST_COLS = 5, HIST_CAP = 4096, PK = 8 };
/* chamber states: follows the applied pressure, isolated with its gas, empty pocket */
enum { CH_FED = 0, CH_GAS = 1, CH_EMPTY = 2 };

typedef struct {
  double b[6];    /* reference gradients */
  double w;       /* A0 h E/(1-nu^2) */
  int n[3];       /* dofs */
  int pres;       /* 1: carries pressure */
  int t[3];       /* where its nodal forces go: offsets into pk (pack_items) */
} mem_elem;
/* elem_blocks reads b and w as the first 7 of 8 doubles (gather8_lanes) */
_Static_assert(offsetof(mem_elem, w) == 6 * sizeof(double) && sizeof(mem_elem) >= 8 * sizeof(double),
               "mem_elem: b then w, then at least 8 more bytes");

typedef struct {
  double k;       /* stiffness */
  int n[4];       /* dofs: wing, wing, edge start, edge end */
  int t[4];       /* where its nodal forces go: offsets into pk (pack_items) */
} mem_hinge;

struct r2i2_mem {
  /* the problem as given to create, its arrays pointing into `copies` (create copies
   * what it keeps; inlet and cover are NULL: read by create only) */
  r2i2_mem_problem p;
  void *copies;
  r2i2_mem_law law;
  int nn, ndof, single;
  int *top, *bot;                  /* planar node -> dof */
  double *x, *y, *z, *vx, *vy, *vz, *mass, *minv;
  /* membrane elements: top sheet 0..ntri-1 (laminate where sealed), then the bottom
   * sheet's unsealed triangles */
  int ne;
  int *en;                         /* 3*ne dofs */
  double *eb;                      /* 6*ne reference gradients */
  double *ew;                      /* A0 h E/(1-nu^2) */
  unsigned char *ep;               /* 1: carries pressure */
  int *ebot;                       /* planar triangle -> bottom element (-1: laminate) */
  int *ech;                        /* per element: chamber (-1: laminate) */
  /* chambers: pressure (gauge), volume, gas p_abs V of the isolated ones, work */
  r2i2_chambers ch;
  unsigned char *ciso;              /* per chamber: CH_FED, CH_GAS or CH_EMPTY */
  double *cp, *cv, *cgas, *cw, *cp0, *cv0, *cs;
  int any_iso;
  /* cache-aware order (curve_order): the packed element arrays (pe, pech, eu, the
   * volume chunks) run along a Hilbert curve over the flat sheet, packed item k being element
   * eo[k] (ek: element -> packed); the dofs and the hinges are numbered along the same
   * curve; dcan: dof -> its index in the plain numbering (top sheet in planar order,
   * then the bottom sheet's own nodes), the order of the checkpoint state */
  int *eo, *ek, *pech, *dcan;
  double *eu;                      /* per packed element: strain energy */
  /* the enclosed volume, summed in the element loop chunk by chunk (FBLK blocks of L
   * elements, the unit of work of a thread, so the sums do not depend on the number of
   * threads): cvol per chunk; per chunk its runs of consecutive elements of one chamber,
   * runs crun[c]..crun[c+1]-1, run r of chamber rch[r] (-1: none) summing to rv[r] */
  double *cvol, *rv;
  int *crun, *rch;
  double *cp6;                     /* per chamber: its pressure / 6 (the pressure kernel's factor) */
  /* hinges */
  int nh;
  int *hn;                         /* 4*nh dofs: wing, wing, edge start, edge end */
  double *hk;                      /* stiffness, N m / rad^2 */
  double *hu;
  /* contact: planar nodes with two solver nodes, penalty on z_top - z_bot < 0 */
  int nc;
  int *ct, *cb;
  double *ck, *cu;
  int contact;                     /* active in the current relaxation (vacuum) */
  /* cohesive seals: pairs, their elastic energy and the damage dissipation */
  r2i2_coh coh;
  double u_coh, d_coh;
  int coh_grew;                    /* the last damage update moved some damage */
  int *coh_new;                    /* scratch: triangles opened in a step */
  double *fp;                      /* cohesive mode: pressure force per dof (3 per dof) */
  /* nodal forces (pack_items): the items are split into nparts parts, one per thread;
   * each part adds its items' forces straight into the sums of the dofs only it touches,
   * and the dofs on the parts' borders (bd, nbd of them) sum their slot lines (nbslot
   * lines of 4 doubles after the dofs' lines in pk; border dof i: slots sp[i]..sp[i+1]-1
   * at offsets si), in item order: no atomics, and the sums do not depend on the
   * number of threads */
  int nparts, nbd, nbslot;
  int *bd, *sp, *si;
  /* PK doubles per dof, one 64-byte cache line: the position x y z . then the force
   * sums fx fy fz . (so that an item's gather and its scatter touch the same line),
   * which the velocity update reads; then the slot lines */
  double *pk;
  int avx2;                        /* the item loops use AVX2 (r2i2_mem_simd) */
  mem_elem *pe;                    /* packed element data */
  mem_hinge *ph;                   /* packed hinge data */
  double k;                        /* E/(1-nu^2) */
  double area_p;                   /* reference area under pressure */
  double dt, dt_stable, added_mass, dt_contact;
  /* state */
  double t, pres, ke, u_m, u_b, u_c, vol, work, diss;
  double hist[HIST_COLS * HIST_CAP];
  int nhist, hist_every;
  long step_count;
  /* checkpoint: the hook called between steps, and the relaxation in progress (to
   * resume one from a checkpoint: r2i2_mem_state_get/set in explicit.c) */
  r2i2_mem_hook_fn hook;
  void *hook_ctx;
  int resume;
  double rx_p0, rx_p, rx_tau, rx_ke_prev, rx_el;
  long rx_n;
  int rx_inc;                      /* load increment in progress, 1-based */
  int quasi_static;                /* r2i2_mem_set_quasi_static: no ramp to wait for at p = ps */
};

/* ---- forces.c: the force pass */

/* The packed copies of the elements and hinges (pe, ph, pech), the thread parts, the
 * force sums and their border slots (pk, bd, sp, si) and the volume runs (cvol, crun,
 * rch, rv) that r2i2_mem_element_forces reads; once, at the end of the build. */
int r2i2_mem_pack_items(r2i2_mem *m);

/* Element, hinge, contact and cohesive forces into the force half of pk at applied
 * pressure p, per-item energies, chamber pressures and volumes; with advance, the
 * positions first move by dt v. */
void r2i2_mem_element_forces(r2i2_mem *m, double p, int advance, double dt);

/* Strain, bending, contact and cohesive energy from the per-item energies of the last
 * force pass. */
void r2i2_mem_sum_energy(r2i2_mem *m);

/* Recompute the forces, energies, chamber volumes and pressures at the current positions
 * and applied pressure p (after the positions were set from outside the explicit loop). */
void r2i2_mem_refresh(r2i2_mem *m, double p);

/* x[a] = the position of dof n[a], a < cnt */
void r2i2_mem_gather_x(const r2i2_mem *m, const int *n, int cnt, double x[][3]);

/* The volume element e (plain order) adds under its sheet at the current positions */
double r2i2_mem_element_volume(const r2i2_mem *m, int e);

#endif
