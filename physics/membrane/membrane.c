/* r2i2 membrane — the scene's "membrane" physics (ops table) on top of solver.h. */
#include "physics/membrane/membrane.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "io/csv.h"
#include "io/fields.h"
#include "io/summary.h"
#include "mesh/locate.h"
#include "physics/membrane/chambers.h"
#include "physics/membrane/curvature.h"
#include "physics/membrane/figure.h"
#include "physics/membrane/measures.h"
#include "physics/membrane/fill.h"
#include "physics/membrane/newton.h"
#include "physics/membrane/solver.h"
#include "law/bond.h"
#include "scene/fields.h"
#include "scene/progress.h"
#include "scene/scene.h"

/* With nested iteration the pressure work is the coarse path's integral of p dV plus
 * p dV on each finer level at the stage pressure: an estimate whose error is the meshes'
 * difference in stored energy (11-16 % on the converged 28x28 case), so the balance is
 * not a check there. */
#define NESTED_WORK_NOTE                                                                                               \
  "not checked: with nested iteration (solver.membrane.coarse_levels) the pressure work is the coarse path's "       \
  "integral of p dV plus p dV on the finer meshes at the stage pressure, an estimate"

/* What the nested iteration's coarse levels did (solver.membrane.coarse_levels). */
typedef struct {
  int levels;                     /* coarse levels used (0: the path ran on the case mesh) */
  int iterations, factorizations, bifurcations;
  double p_bifurcation;           /* the first unstable equilibrium on the coarse path, Pa */
  double wall;                    /* s: meshing, building and solving the coarse levels */
  long smoothing_steps;           /* explicit steps smoothing the carried shapes (smooth_carried) */
  double smoothing_wall, smoothing_residual; /* s; the residual after the last smoothing */
  int path_n;                     /* the coarsest level's load path: pressure (Pa) and volume (m^3) */
  double path_p[R2I2_NEWTON_PATH_MAX], path_v[R2I2_NEWTON_PATH_MAX];
} coarse_stats;

/* A supplied stage's fill through its tube (fill.h). */
typedef struct {
  int computed;
  r2i2_fill_result r;
  double conductance;             /* m^3 / (Pa s) */
  double reynolds_max;
  const char *why_not;            /* when not computed */
} fill_stats;

/* A transition carried by the explicit solver and finished by Newton
 * (solver.membrane.handoff_tol): the explicit part. */
typedef struct {
  int used;                       /* 1: the stage's state is Newton's from the explicit near-rest state */
  long steps;
  double residual, energy_ratio;  /* at the hand-off */
  double wall;                    /* s */
} handoff_stats;

typedef struct {
  r2i2_mem *m;
  unsigned char *sealed, *want;   /* ntri: the built seal pattern, the one a stage asks for
                                   * (1 fused laminate, 2 cohesive heater seal) */
  unsigned char *cover;           /* ntri: heater fabric bonded on the top (1) / bottom (2) sheet */
  double *top, *bot, *mid;        /* 3*nnodes positions */
  double *cell;                   /* ntri scratch */
  double *curv;                   /* nnodes: Gaussian curvature of the mid-surface */
  double *gc, *sm;                /* nnodes scratch: cohesive G_c and sigma_max per node */
  r2i2_curvature_stats kstat;
  double *disp;                   /* the store's "displacement" */
  double *coh_dmg;                /* cohesive mode: the store's "cohesive_damage" (per node the
                                   * damage of its pair, -1 where it has none) */
  int rebuilds;                   /* solver rebuilds (seal pattern changes) after the first build */
  int carried;                    /* the solver was rebuilt and took the sheets' state: not yet solved */
  const char *start;              /* how the stage's solver started: "rest" (the first build), "continued" (the
                                     last stage's), "carried" (rebuilt from the sheets' state), "flat" (rebuilt flat),
                                     "pressed" (rebuilt flat after a vacuum stage the membrane did not run) */
  int rb_stage, rb_stage_count;   /* ... of them in stage rb_stage */
  long steps;                     /* total steps taken */
  double wall;                    /* s spent relaxing */
  double cpu;                     /* process CPU s spent relaxing (all threads) */
  double t_last;                  /* case time of the last state, s */
  int fields_at_last;             /* fields written at t_last */
  int warned_vacuum;
  int in_relax;                   /* inside r2i2_mem_relax (its hook may checkpoint) */
  r2i2_mem_status last;
  r2i2_mem_newton *nw;            /* the quasi-static solver on m (built when a stage uses it) */
  r2i2_mem_newton_status nst;     /* its last solve or stability check */
  int last_quasistatic;           /* the last stage's equilibrium came from it */
  coarse_stats coarse;            /* its last nested iteration (levels 0: none) */
  handoff_stats handoff;          /* the last stage's explicit transition finished by Newton */
  char shape_stage[64];           /* the stage whose end state the shape measures last wrote */
  fill_stats fill;                /* the last stage's fill through the inlet (a stage with `supply`) */
  int certified;                  /* nst holds a stability check of the last state */
} membrane;

static int mem_hook(void *ctx, r2i2_mem *m)
{
  const double *rows = NULL;
  int nrow = r2i2_mem_history(m, &rows); /* rows of (step, time, pressure, residual, KE/IE) */
  if (nrow > 0)
    r2i2_scene_progress_quantity(ctx, NAN, "residual", rows[5 * (nrow - 1) + 3], "");
  return r2i2_scene_poll(ctx);
}

/* Process CPU time, s (all threads): on a shared machine the honest measure of cost. */
static double cpu_time(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
    return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void membrane_destroy(void **content)
{
  if (!content || !*content)
    return;
  membrane *mb = *content;
  r2i2_mem_newton_destroy(&mb->nw);
  r2i2_mem_destroy(&mb->m);
  free(mb->sealed);
  free(mb->want);
  free(mb->cover);
  free(mb->top);
  free(mb->bot);
  free(mb->mid);
  free(mb->cell);
  free(mb->curv);
  free(mb->gc);
  free(mb->sm);
  free(mb);
  *content = NULL;
}

static int membrane_setup(r2i2_scene *scene, void **content)
{
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  membrane *mb = calloc(1, sizeof *mb);
  R2I2_CHECK(mb, R2I2_MEMORY, "cannot allocate the membrane physics");
  mb->start = "rest";
  size_t nn = (size_t)mesh->nnodes, nt = (size_t)mesh->ntri;
  mb->sealed = calloc(nt, 1);
  mb->want = calloc(nt, 1);
  mb->cover = calloc(nt, 1);
  mb->top = calloc(3 * nn, sizeof(double));
  mb->bot = calloc(3 * nn, sizeof(double));
  mb->mid = calloc(3 * nn, sizeof(double));
  mb->cell = calloc(nt, sizeof(double));
  mb->curv = calloc(nn, sizeof(double));
  mb->gc = calloc(nn, sizeof(double));
  mb->sm = calloc(nn, sizeof(double));
  if (!mb->sealed || !mb->want || !mb->cover || !mb->top || !mb->bot || !mb->mid || !mb->cell || !mb->curv || !mb->gc || !mb->sm) {
    void *c = mb;
    membrane_destroy(&c);
    R2I2_FAIL(R2I2_MEMORY, "cannot allocate the membrane physics for %zu triangles", nt);
  }
  int rc = r2i2_store_publish(r2i2_scene_store(scene), R2I2_FIELD_DISPLACEMENT, R2I2_ON_NODES, 3, &mb->disp);
  if (rc == 0 && r2i2_scene_case(scene)->solver.seal.mode == R2I2_SEALMODE_COHESIVE) {
    rc = r2i2_store_publish(r2i2_scene_store(scene), R2I2_FIELD_COHESIVE_DAMAGE, R2I2_ON_NODES, 1, &mb->coh_dmg);
    for (size_t i = 0; rc == 0 && i < nn; ++i)
      mb->coh_dmg[i] = -1.0; /* no pair before the solver is built */
  }
  mb->rb_stage = -1;
  if (rc < 0) {
    void *c = mb;
    membrane_destroy(&c);
    return r2i2_error_trace(rc, __FILE__, __LINE__, __func__);
  }
  *content = mb;
  return 0;
}

/* The seal pattern of stage st: perimeter and pre-patterned seals (fused, 1), the heaters
 * the stage prescribes and the cells the seal physics has marked set (fused, 1; with
 * solver.seal.mode = cohesive these heater seals are cohesive, 2). */
static void seals_on(r2i2_scene *scene, int st, const r2i2_mesh *mesh, const r2i2_locator *scene_mesh,
                     unsigned char *sealed)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_stage *stage = &c->stages[st];
  const double *set = r2i2_store_get(r2i2_scene_store(scene), R2I2_FIELD_SEAL_SET, R2I2_ON_CELLS, 1);
  const int heat = c->solver.seal.mode == R2I2_SEALMODE_COHESIVE ? 2 : 1;
  for (int t = 0; t < mesh->ntri; ++t) {
    int s = (mesh->region[t] & (R2I2_REGION_PERIMETER | R2I2_REGION_SEAL)) != 0;
    int ht = mesh->heater_top[t], hb = mesh->heater_bottom[t];
    if (!s && stage->prescribed && ((ht >= 0 && stage->prescribed[ht]) || (hb >= 0 && stage->prescribed[hb])))
      s = heat;
    if (!s && set) {
      int ts = t; /* the scene mesh's triangle under this one's centroid */
      if (scene_mesh) {
        const int *v = &mesh->tri[3 * t];
        double w[3];
        ts = r2i2_locator_nearest(scene_mesh, (mesh->xy[2 * v[0]] + mesh->xy[2 * v[1]] + mesh->xy[2 * v[2]]) / 3.0,
                                  (mesh->xy[2 * v[0] + 1] + mesh->xy[2 * v[1] + 1] + mesh->xy[2 * v[2] + 1]) / 3.0, w);
      }
      if (ts >= 0 && set[ts] > 0.5)
        s = heat;
    }
    sealed[t] = (unsigned char)s;
  }
}

static void stage_seals(r2i2_scene *scene, int st, unsigned char *sealed)
{
  seals_on(scene, st, r2i2_scene_mesh(scene), NULL, sealed);
}

/* Does the seal pattern want (stage_seals) need a new solver? Fused mode: any change.
 * Cohesive mode (docs/scene.md, "The coupled release"): a triangle built cohesive stays
 * in the solver while the seal physics still has a bond at one of its nodes (hot, not
 * set, not yet open) or the membrane's pair damage there has begun (the membrane decides
 * its release: an opened triangle stays as an open cohesive one); the solver is rebuilt
 * only when a fused triangle changes, a new heater seal appears, a set seal re-forms
 * (seal_set) on a triangle whose cohesive element has opened, or a cohesive triangle is
 * neither bonded nor damaged any more (a prescribed seal the stage drops). On a rebuild
 * want keeps the still-bonded cohesive triangles. */
/* The last vacuum stage between the membrane's last stage and st that the membrane did
 * not run (NULL: none): the sheets were pressed together there. */
static const char *pressed_between(const r2i2_case *c, int last, int st)
{
  const char *name = NULL;
  for (int k = last < 0 ? st : last + 1; k < st; ++k)
    if (c->stages[k].pressure < 0)
      name = c->stages[k].name;
  return name;
}

static int pattern_changed(r2i2_scene *scene, membrane *mb)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  if (!mb->m)
    return 1;
  if (c->solver.seal.mode != R2I2_SEALMODE_COHESIVE)
    return memcmp(mb->want, mb->sealed, (size_t)mesh->ntri) != 0;
  r2i2_store *store = r2i2_scene_store(scene);
  const double *D = r2i2_store_get(store, R2I2_FIELD_BOND_DEGREE, R2I2_ON_NODES, 1);
  const double *set = r2i2_store_get(store, R2I2_FIELD_SEAL_SET, R2I2_ON_CELLS, 1);
  r2i2_mem_cohesive_cells(mb->m, mb->cell); /* 1 closed, 2 open */
  int changed = 0;
  for (int t = 0; t < mesh->ntri; ++t) {
    int w = mb->want[t], s = mb->sealed[t];
    const int *v = &mesh->tri[3 * t];
    if (s == 2 && w == 0) {
      int bonded = 0, damaged = 0;
      for (int a = 0; a < 3; ++a) {
        bonded |= D && D[v[a]] > 0;
        damaged |= mb->coh_dmg[v[a]] > 0;
      }
      if (bonded)
        mb->want[t] = 2; /* hot but not open: the membrane's pairs decide */
      else if (!damaged)
        changed = 1;
    } else if ((w == 1) != (s == 1) || (w == 2 && s != 2))
      changed = 1;
    else if (w == 2 && mb->cell[t] == 2.0 && set && set[t] > 0.5)
      changed = 1; /* re-formed on an opened triangle (under vacuum the sheets lie flat) */
  }
  return changed;
}

/* limits.max_explicit_steps and limits.max_wall_time, up front: the steps the membrane
 * stages from the present one on can take (each at most its duration over the step, all
 * together at most what is left of solver.membrane.max_steps), times the elements, times
 * limits.triangle_step_cost. */
static int check_budgets(r2i2_scene *scene, membrane *mb)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_limits *L = &c->limits;
  double dt = r2i2_mem_step(mb->m), steps = 0;
  /* stages the quasi-static solver takes (inflations with fused seals) have no steps */
  const int newton = c->solver.membrane.method == R2I2_MEMBRANE_QUASISTATIC && c->solver.seal.mode == R2I2_SEALMODE_FUSED;
  for (int st = r2i2_scene_stage(scene); st < c->nstages; ++st)
    if (r2i2_scene_runs(scene, st, R2I2_PHYS_MEMBRANE) && !(newton && c->stages[st].pressure > 0))
      steps += ceil(c->stages[st].duration / dt);
  steps = fmin(steps, (double)(c->solver.membrane.max_steps - mb->steps));
  double tsteps = steps * r2i2_mem_triangles(mb->m), est = tsteps * L->triangle_step_cost;
  r2i2_log_info(r2i2_scene_log(scene), "membrane: at most %.4g explicit steps left (step %.3g s; the stage durations and "
                                       "solver.membrane.max_steps bound them), %.3g triangle-steps: an upper bound of "
                                       "%.3g s of wall time at %.3g s per triangle-step (a stage that comes to rest "
                                       "ends sooner)",
                steps, dt, tsteps, est, L->triangle_step_cost);
  R2I2_CHECK(L->max_explicit_steps <= 0 || steps <= L->max_explicit_steps, R2I2_LIMIT,
             "membrane: the stages from '%s' on may take %.10g explicit steps (step %.3g s, stage durations up to "
             "solver.membrane.max_steps = %ld), more than limits.max_explicit_steps = %.4g; shorten the stages, "
             "coarsen the mesh, or raise the limit (--set limits.max_explicit_steps=%.0f)",
             c->stages[r2i2_scene_stage(scene)].name, steps, dt, c->solver.membrane.max_steps, L->max_explicit_steps,
             ceil(steps));
  double left = L->max_wall_time - r2i2_scene_wall_used(scene);
  R2I2_CHECK(L->max_wall_time <= 0 || est <= left, R2I2_LIMIT,
             "membrane: the explicit stages from '%s' on are estimated at %.6g s of wall time (%.10g steps x %d "
             "elements x limits.triangle_step_cost = %.3g s), more than the %.3g s left of limits.max_wall_time = "
             "%.6g s; coarsen the mesh, shorten the stages, or raise the limit (--set limits.max_wall_time=\"%.0f s\")",
             c->stages[r2i2_scene_stage(scene)].name, est, steps, r2i2_mem_triangles(mb->m), L->triangle_step_cost,
             fmax(left, 0.0), L->max_wall_time, ceil(1.5 * (est + r2i2_scene_wall_used(scene))));
  return 0;
}

/* Cohesive seals: G_c and sigma_max per node from the bond law's strength at the
 * node's temperature (temperature in the store, else the
 * ambient temperature) and its bond degree (bond_degree in the store, else 1: a
 * prescribed seal is a full bond). Called at build and before every macro-step. */
static int cohesive_strength(r2i2_scene *scene, membrane *mb, double *gc, double *sm)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  r2i2_store *store = r2i2_scene_store(scene);
  r2i2_bond_params sp;
  R2I2_CALL(r2i2_bond_params_from_case(c, &sp));
  const double *T = r2i2_store_get(store, R2I2_FIELD_TEMPERATURE, R2I2_ON_NODES, 1);
  const double *D = r2i2_store_get(store, R2I2_FIELD_BOND_DEGREE, R2I2_ON_NODES, 1);
  double t_amb = r2i2_material_value(&c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
  for (int i = 0; i < mesh->nnodes; ++i) {
    double Ti = T ? T[i] : t_amb, Di = D && D[i] > 0 ? D[i] : 1.0;
    gc[i] = r2i2_bond_fracture_energy(&sp, Ti, Di, 0.0);
    sm[i] = r2i2_bond_peak_traction(&sp, Ti, Di, 0.0);
  }
  if (mb->m)
    R2I2_CALL(r2i2_mem_cohesive_strength(mb->m, gc, sm));
  return 0;
}

/* The membrane problem of the case on a mesh of its layout with the seal pattern sealed
 * (fused laminate where 1); cover (ntri) and inlet (2) are the caller's storage. */
static int case_problem(r2i2_scene *scene, const r2i2_mesh *mesh, const unsigned char *sealed, unsigned char *cover,
                        double *inlet, int say, r2i2_mem_problem *pp)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_material *sheet = &c->materials[R2I2_CARD_SHEET];
  r2i2_mem_problem p;
  r2i2_mem_problem_default(&p);
  p.nnodes = mesh->nnodes;
  p.xy = mesh->xy;
  p.ntri = mesh->ntri;
  p.tri = mesh->tri;
  p.sealed = sealed;
  p.E = r2i2_material_value(sheet, R2I2_SHEET_YOUNGS_MODULUS);
  p.nu = r2i2_material_value(sheet, R2I2_SHEET_POISSON_RATIO);
  p.thickness = r2i2_material_value(sheet, R2I2_SHEET_THICKNESS);
  p.density = r2i2_material_value(sheet, R2I2_SHEET_DENSITY);
  p.set = c->solver.membrane;
  p.bending = c->solver.membrane.bending;
  p.rayleigh_alpha = 0;
  if (p.set.heater_laminate) { /* the heater fabric bonded to its sheet: mb->cover, bit 1 top, 2 bottom */
    const r2i2_material *ht = &c->materials[R2I2_CARD_HEATER];
    p.lam_E = r2i2_material_value(ht, R2I2_HEATER_YOUNGS_MODULUS);
    p.lam_h = r2i2_material_value(ht, R2I2_HEATER_THICKNESS);
    p.lam_areal_mass = r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS);
    R2I2_CHECK(isfinite(p.lam_E), R2I2_INTERNAL, "heater card '%s' has no youngs_modulus (the case reader checks it)",
               ht->card);
    int ntop = 0, nbot = 0;
    for (int t = 0; t < mesh->ntri; ++t) {
      cover[t] = (unsigned char)((mesh->heater_top[t] >= 0 ? 1 : 0) | (mesh->heater_bottom[t] >= 0 ? 2 : 0));
      ntop += mesh->heater_top[t] >= 0;
      nbot += mesh->heater_bottom[t] >= 0;
    }
    p.cover = cover;
    double eh = p.lam_E * p.lam_h, es = p.E * p.thickness;
    if (say)
      r2i2_log_info(r2i2_scene_log(scene),
                  "membrane: heater laminate on %d top and %d bottom triangles: heater E h = %.4g N/m (the sheet's "
                  "%.4g N/m, +%.1f %%), bending stiffness %.4g N m (sheet %.4g N m), %.4g kg/m^2",
                  ntop, nbot, eh, es, 100.0 * eh / es, r2i2_mem_laminate_bending(&p, 1, 1, 0),
                  r2i2_mem_laminate_bending(&p, 1, 0, 0), p.lam_areal_mass);
  }
  if (p.set.chambers == R2I2_CHAMBERS_INLET) {
    R2I2_CHECK(c->layout.has_inlet, R2I2_CASE,
               "solver.membrane.chambers = inlet needs geometry.inlet (the point where the gas enters); add "
               "geometry.inlet.at or use chambers: connected");
    inlet[0] = c->layout.inlet.x;
    inlet[1] = c->layout.inlet.y;
    p.inlet = inlet;
  }
  if (p.set.damping == R2I2_DAMPING_RAYLEIGH) {
    /* mass-proportional damping near critical for the slowest membrane mode of the
     * device: 2 omega_1, omega_1 ~ pi c_t / L with the tension wave speed at 15 kPa */
    double xmin = INFINITY, xmax = -INFINITY;
    for (int i = 0; i < mesh->nnodes; ++i) {
      xmin = fmin(xmin, mesh->xy[2 * i]);
      xmax = fmax(xmax, mesh->xy[2 * i]);
    }
    p.rayleigh_alpha = 2.0 * M_PI * 30.0 / (xmax - xmin);
  }
  *pp = p;
  return 0;
}

static int build_solver(r2i2_scene *scene, membrane *mb)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  r2i2_mem_problem p;
  double inlet[2];
  R2I2_CALL(case_problem(scene, mesh, mb->want, mb->cover, inlet, 1, &p));
  r2i2_mem_newton_destroy(&mb->nw);
  r2i2_mem_destroy(&mb->m);
  /* cohesive heater seals (want = 2): their own pattern and the strength per node */
  int ncoh = 0;
  for (int t = 0; t < mesh->ntri; ++t)
    ncoh += mb->want[t] == 2;
  unsigned char *fused = NULL, *coh = NULL;
  if (ncoh > 0) {
    fused = malloc((size_t)mesh->ntri);
    coh = malloc((size_t)mesh->ntri);
    int rc = fused && coh ? 0 : R2I2_MEMORY;
    for (int t = 0; rc == 0 && t < mesh->ntri; ++t) {
      fused[t] = mb->want[t] == 1;
      coh[t] = mb->want[t] == 2;
    }
    if (rc == 0)
      rc = cohesive_strength(scene, mb, mb->gc, mb->sm);
    p.sealed = fused;
    p.cohesive = coh;
    p.coh_gc = mb->gc;
    p.coh_smax = mb->sm;
    p.coh_viscosity = c->solver.seal.viscosity;
    if (rc == 0)
      rc = r2i2_mem_create(&p, &mb->m);
    free(fused);
    free(coh);
    R2I2_CHECK(rc != R2I2_MEMORY || mb->m, R2I2_MEMORY, "cannot allocate the cohesive seal arrays");
    R2I2_CALL(rc);
    r2i2_log_info(r2i2_scene_log(scene),
                  "membrane: %d cohesive heater-seal triangles (solver.seal.mode = cohesive), %d node pairs", ncoh,
                  r2i2_mem_cohesive_pairs(mb->m));
  } else
    R2I2_CALL(r2i2_mem_create(&p, &mb->m));
  r2i2_mem_set_hook(mb->m, mem_hook, scene);
  memcpy(mb->sealed, mb->want, (size_t)mesh->ntri);
  R2I2_CALL(check_budgets(scene, mb));
  int nsealed = 0;
  for (int t = 0; t < mesh->ntri; ++t)
    nsealed += mb->sealed[t] == 1;
  r2i2_log *log = r2i2_scene_log(scene);
  int nch = r2i2_mem_chambers(mb->m), niso = 0;
  for (int k = 0; k < nch; ++k) {
    r2i2_mem_chamber ck;
    r2i2_mem_chamber_get(mb->m, k, &ck);
    niso += ck.isolated;
  }
  r2i2_log_info(log, "membrane: %d chamber%s, %d not fed by the inlet%s", nch, nch == 1 ? "" : "s", niso,
                niso ? " (empty pockets: no gas, their sheets held together)" : "");
  r2i2_log_info(log, "membrane: %d elements (%d sealed laminate triangles), %d hinges; stable step %.3g s%s",
                r2i2_mem_triangles(mb->m), nsealed, r2i2_mem_hinges(mb->m), r2i2_mem_stable_step(mb->m),
                p.set.mass_scaling > r2i2_mem_stable_step(mb->m) ? ", mass scaled" : "");
  if (p.set.mass_scaling > r2i2_mem_stable_step(mb->m))
    r2i2_log_info(log, "membrane: mass scaling to a %.3g s step adds %.3g times the sheet mass", r2i2_mem_step(mb->m),
                  r2i2_mem_added_mass(mb->m));
  return 0;
}

static int update_positions(const r2i2_mesh *mesh, membrane *mb)
{
  r2i2_mem_positions(mb->m, 0, mb->top);
  r2i2_mem_positions(mb->m, 1, mb->bot);
  for (int i = 0; i < mesh->nnodes; ++i)
    for (int d = 0; d < 3; ++d) {
      mb->mid[3 * i + d] = 0.5 * (mb->top[3 * i + d] + mb->bot[3 * i + d]);
      double ref = d < 2 ? mesh->xy[2 * i + d] : 0.0;
      mb->disp[3 * i + d] = mb->mid[3 * i + d] - ref;
    }
  return r2i2_mem_gaussian_curvature(mesh->nnodes, mesh->ntri, mesh->tri, mb->mid, mb->curv, &mb->kstat);
}

static int write_fields(r2i2_scene *scene, membrane *mb, double t)
{
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  r2i2_fields *f = r2i2_scene_fields(scene);
  if (!f || !mb->m)
    return 0;
  R2I2_CALL(r2i2_scene_output_time(scene, t));
  size_t nn = (size_t)mesh->nnodes;
  double *d = malloc(3 * nn * sizeof(double));
  R2I2_CHECK(d, R2I2_MEMORY, "cannot allocate %zu displacements", nn);
  int rc = 0;
  R2I2_CALL_GOTO(rc, done, r2i2_fields_node(f, "displacement", 3, mb->disp));
  for (int s = 0; s < 2; ++s) {
    const double *x = s ? mb->bot : mb->top;
    for (size_t i = 0; i < nn; ++i)
      for (int k = 0; k < 3; ++k)
        d[3 * i + k] = x[3 * i + k] - (k < 2 ? mesh->xy[2 * i + k] : 0.0);
    R2I2_CALL_GOTO(rc, done, r2i2_fields_node(f, s ? "displacement_bottom" : "displacement_top", 3, d));
    static const char *const names[2][3] = {{"stress_max_top", "stress_min_top", "wrinkle_top"},
                                            {"stress_max_bottom", "stress_min_bottom", "wrinkle_bottom"}};
    for (int q = 0; q < 3; ++q) {
      r2i2_mem_stresses(mb->m, s, q == 0 ? mb->cell : NULL, q == 1 ? mb->cell : NULL, q == 2 ? mb->cell : NULL);
      R2I2_CALL_GOTO(rc, done, r2i2_fields_cell(f, names[s][q], 1, mb->cell));
    }
  }
  for (int t2 = 0; t2 < mesh->ntri; ++t2)
    mb->cell[t2] = mb->sealed[t2];
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell(f, "membrane_sealed", 1, mb->cell));
  if (r2i2_mem_cohesive_pairs(mb->m) > 0) { /* 1 closed, 2 open (pressurised) cohesive seal */
    r2i2_mem_cohesive_cells(mb->m, mb->cell);
    R2I2_CALL_GOTO(rc, done, r2i2_fields_cell(f, "cohesive_seal", 1, mb->cell));
  }
  const int *of = r2i2_mem_chamber_of(mb->m);
  for (int t2 = 0; t2 < mesh->ntri; ++t2)
    mb->cell[t2] = of[t2];
  R2I2_CALL_GOTO(rc, done, r2i2_fields_cell(f, "chamber", 1, mb->cell));
  R2I2_CALL_GOTO(rc, done, r2i2_fields_node(f, "gaussian_curvature", 1, mb->curv));
done:
  free(d);
  return rc;
}

static const char *stage_key(char *key, size_t n, const char *stage, const char *name)
{
  snprintf(key, n, "stages.%s.membrane.%s", stage, name);
  return key;
}

/* stage NULL: the top level's key membrane.NAME, else the stage's. */
static const char *shape_key(char *key, size_t n, const char *stage, const char *name)
{
  if (!stage) {
    snprintf(key, n, "membrane.%s", name);
    return key;
  }
  return stage_key(key, n, stage, name);
}

/* The measures of the shape the sheets have now, for a stage's summary or (stage NULL)
 * the top level's: bend angle both ways (end arms, and the bend axis's fit), the arm
 * turn, twist, volume, Gaussian curvature. The log line names the stage. */
static int shape_measures(r2i2_scene *scene, const membrane *mb, const char *stage)
{
  r2i2_summary *s = r2i2_scene_summary(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  char k[256];
  r2i2_mem_energy e;
  r2i2_mem_energy_get(mb->m, &e);
  R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "volume"), e.volume, "m^3"));
  R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "gaussian_curvature.min"), mb->kstat.min, "1/m^2"));
  R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "gaussian_curvature.max"), mb->kstat.max, "1/m^2"));
  R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "gaussian_curvature.mean_abs"), mb->kstat.mean_abs,
                                "1/m^2"));
  R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "gaussian_curvature.integral"), mb->kstat.integral,
                                "1"));
  r2i2_bend_measure bm;
  int rbm = r2i2_mem_bend_measure(mesh->nnodes, mesh->xy, mb->mid, &bm);
  R2I2_CALL(rbm < 0 ? rbm : 0);
  if (rbm == 0) {
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "bend_angle.included"), bm.included, "deg"));
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "bend_angle.deflection"), bm.deflection, "deg"));
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "twist_angle"), bm.twist, "deg"));
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "twist_angle_signed"), bm.twist_signed, "deg"));
    if (stage)
      r2i2_log_info(r2i2_scene_log(scene), "membrane: stage '%s': bend angle %.2f deg included (%.2f deg deflection), "
                    "twist %+.2f deg, volume %.4g cm^3", stage, bm.included, bm.deflection, bm.twist_signed,
                    e.volume * 1e6);
  }
  r2i2_bend_axis ba;
  int rba = r2i2_mem_bend_axis(mesh->nnodes, mesh->xy, mesh->ntri, mesh->tri, mb->mid, &ba);
  R2I2_CALL(rba < 0 ? rba : 0);
  if (rba == 0) {
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "bend_angle.axis_included"), ba.included, "deg"));
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "bend_angle.axis_deflection"), ba.deflection, "deg"));
    R2I2_CALL(r2i2_summary_number(s, shape_key(k, sizeof k, stage, "bend_angle.arm_turn"),
                                  fmax(ba.arm_turn[0], ba.arm_turn[1]), "deg"));
  }
  return 0;
}

/* (stored + kinetic + dissipated) / pressure work - 1 into key; with nested iteration the
 * work is an estimate, so the balance is null there and note_key says why. */
static int energy_balance(r2i2_summary *s, const membrane *mb, const r2i2_mem_energy *e, const char *key,
                          const char *note_key)
{
  double bal = e->pressure_work != 0 ? (e->strain_energy + e->bending_energy + e->contact_energy +
                                        e->kinetic_energy + e->dissipated + e->cohesive_energy +
                                        e->cohesive_dissipated) / e->pressure_work - 1.0
                                     : 0.0;
  if (mb->last_quasistatic && mb->coarse.levels > 0) {
    bal = NAN;
    R2I2_CALL(r2i2_summary_string(s, note_key, NESTED_WORK_NOTE));
  }
  return r2i2_summary_number(s, key, bal, "1");
}

/* The method that gave the last stage's state, as summary.json names it. */
static const char *method_name(const membrane *mb)
{
  return mb->handoff.used ? "explicit_then_quasistatic" : mb->last_quasistatic ? "quasistatic" : "explicit";
}

static int stage_summary(r2i2_scene *scene, membrane *mb, const char *stage, double wall)
{
  r2i2_summary *s = r2i2_scene_summary(scene);
  char k[256], k2[256];
  const r2i2_mem_status *st = &mb->last;
  R2I2_CALL(r2i2_summary_bool(s, stage_key(k, sizeof k, stage, "converged"), st->converged));
  R2I2_CALL(r2i2_summary_string(s, stage_key(k, sizeof k, stage, "method"), method_name(mb)));
  if (mb->fill.computed) {
    const fill_stats *f = &mb->fill;
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "fill.time"), f->r.time, "s"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "fill.pressure_end"), f->r.p_end, "Pa"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "fill.tube_conductance"), f->conductance,
                                  "m^3/(Pa s)"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "fill.mass_flow_max"), f->r.mass_flow_max, "kg/s"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "fill.reynolds_max"), f->reynolds_max, "1"));
    R2I2_CALL(r2i2_summary_string(s, stage_key(k, sizeof k, stage, "fill.meaning"),
                                  "time from the stage's start until the chamber, fed through the supply's tube "
                                  "(isothermal laminar Poiseuille flow, d(P V)/dt = pi d^4 (P_s^2 - P^2) / (256 mu L)) "
                                  "and taking the equilibrium shape at each pressure, reaches 0.99 of the supply's "
                                  "gauge pressure; the stage ends then"));
  } else if (mb->fill.why_not)
    R2I2_CALL(r2i2_summary_string(s, stage_key(k, sizeof k, stage, "fill.not_computed"), mb->fill.why_not));
  if (mb->handoff.used) {
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "transition.steps"), mb->handoff.steps));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "transition.residual"), mb->handoff.residual, "1"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "transition.energy_ratio"), mb->handoff.energy_ratio,
                                  "1"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "transition.wall_time"), mb->handoff.wall, "s"));
  }
  if (mb->certified) {
    const r2i2_mem_newton_status *ns = &mb->nst;
    R2I2_CALL(r2i2_summary_bool(s, stage_key(k, sizeof k, stage, "stable"), ns->stable));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "lowest_eigenvalue"), ns->lambda_min, "N/m"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "lowest_eigenvalue_relative"),
                                  ns->lambda_min / ns->lambda_scale, "1"));
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "hessian.factorizations"), ns->factorizations));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "hessian.factor_entries"), ns->factor_nnz, "1"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "hessian.assembly.wall_time"), ns->t_assembly, "s"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "hessian.factorization.wall_time"), ns->t_factor,
                                  "s"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "hessian.solves.wall_time"), ns->t_solve, "s"));
    R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "hessian.eigenvalue.wall_time"), ns->t_eigen, "s"));
  }
  if (mb->last_quasistatic) {
    const r2i2_mem_newton_status *ns = &mb->nst;
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "load_steps"), ns->load_steps));
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "newton_iterations"), ns->iterations));
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "factorizations"), ns->factorizations));
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "bifurcations"), ns->bifurcations));
    if (ns->bifurcations > 0)
      R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "bifurcation_pressure"), ns->p_bifurcation, "Pa"));
    R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "coarse.levels"), mb->coarse.levels));
    if (mb->coarse.levels > 0) {
      R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "coarse.newton_iterations"), mb->coarse.iterations));
      R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "coarse.factorizations"), mb->coarse.factorizations));
      R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "coarse.bifurcations"), mb->coarse.bifurcations));
      if (mb->coarse.bifurcations > 0)
        R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "coarse.bifurcation_pressure"),
                                      mb->coarse.p_bifurcation, "Pa"));
      R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "coarse.wall_time"), mb->coarse.wall, "s"));
      R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "coarse.smoothing_steps"),
                                 mb->coarse.smoothing_steps));
      R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "coarse.smoothing.wall_time"),
                                    mb->coarse.smoothing_wall, "s"));
    }
  }
  R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "steps"), st->steps));
  R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "residual"), st->residual, "1"));
  R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "energy_ratio"), st->energy_ratio, "1"));
  R2I2_CALL(r2i2_summary_number(s, stage_key(k, sizeof k, stage, "wall_time"), wall, "s"));
  R2I2_CALL(r2i2_summary_int(s, stage_key(k, sizeof k, stage, "rebuilds"), mb->rb_stage_count));
  R2I2_CALL(r2i2_summary_string(s, stage_key(k, sizeof k, stage, "start"), mb->start));
  /* the shape at the end of the stage (a case with several seal configurations gets
   * every one; membrane.* holds the last, membrane.stage names it) */
  r2i2_mem_energy e;
  r2i2_mem_energy_get(mb->m, &e);
  R2I2_CALL(energy_balance(s, mb, &e, stage_key(k, sizeof k, stage, "energy_balance_error"),
                           stage_key(k2, sizeof k2, stage, "energy_balance_note")));
  R2I2_CALL(shape_measures(scene, mb, stage));
  snprintf(mb->shape_stage, sizeof mb->shape_stage, "%s", stage);
  return 0;
}

/* The coupled release is done: the solver has cohesive pairs, every one fully damaged,
 * and the seal physics holds no bond (degree >= 0.5) at a node without an open pair. */
static int release_done(r2i2_scene *scene, const membrane *mb)
{
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  const double *D = r2i2_store_get(r2i2_scene_store(scene), R2I2_FIELD_BOND_DEGREE, R2I2_ON_NODES, 1);
  if (r2i2_mem_cohesive_pairs(mb->m) == 0)
    return 0;
  for (int i = 0; i < mesh->nnodes; ++i) {
    double d = mb->coh_dmg[i];
    if ((d >= 0 && d < 1.0) || (D && D[i] >= 0.5 && d < 1.0))
      return 0;
  }
  return 1;
}

/* Why the quasi-static solver cannot take this stage (NULL: it can). *transition = 1
 * when the only reason is a seal pattern changed while inflated: the explicit solver
 * then carries the sheets through the transition and Newton finishes it. */
static const char *quasistatic_limit(const membrane *mb, double p, int *transition)
{
  *transition = 0;
  if (!(p > 0))
    return "the stage is at vacuum or no pressure (the sheets pressed together in contact: a dynamic relaxation)";
  if (r2i2_mem_cohesive_pairs(mb->m) > 0)
    return "cohesive seals carry damage, a history that is not an energy";
  int nch = r2i2_mem_chambers(mb->m);
  for (int k = 0; k < nch; ++k) {
    r2i2_mem_chamber ck;
    r2i2_mem_chamber_get(mb->m, k, &ck);
    if (ck.isolated && !ck.empty)
      return "a chamber keeps trapped gas (its pressure follows its volume)";
  }
  if (mb->carried && r2i2_mem_inflated(mb->m)) {
    *transition = 1;
    return "the seal pattern changed while inflated: the sheets move from their shape to the new equilibrium as a "
           "transition (dynamics), not along a load path";
  }
  return NULL;
}

static void log_note(void *ctx, const char *msg) { r2i2_log_info(ctx, "%s", msg); }

/* A shape carried from a coarser mesh: its folds sit on the coarse mesh's hinges, an
 * error of the finer mesh's shortest wavelengths that a few explicit relaxation steps at
 * the stage pressure remove (the smoother of a multigrid cycle) far more cheaply than
 * Newton's shifted first iterations (design 3 with two coarse levels: the middle level's
 * Newton 43 iterations and 82 factorisations without, 11 and 20 after 1000 steps, the run
 * 31 % shorter; docs/performance.md). The steps' work and damping enter the energy accounts as any
 * relaxation's. */
static int smooth_carried(r2i2_mem *m, double p, long steps, coarse_stats *cs)
{
  if (steps <= 0)
    return 0;
  r2i2_mem_status sm;
  double t0 = r2i2_wall_time();
  R2I2_CALL(r2i2_mem_relax(m, p, 0.0, steps, &sm));
  cs->smoothing_steps += sm.steps;
  cs->smoothing_wall += r2i2_wall_time() - t0;
  cs->smoothing_residual = sm.residual;
  return 0;
}

/* Nested iteration (solver.membrane.coarse_levels = L, a stage that starts from rest):
 * the layout meshed with its element sizes doubled L times, the load path from rest
 * followed on the coarsest mesh, its shape carried to the next finer mesh
 * (r2i2_mem_take_shape) and Newton at the stage pressure there, and so on; the case
 * mesh's model gets the finest level's shape. A level that does not converge ends the
 * nesting with a warning (mb->coarse.levels = 0): the path is then followed on the case
 * mesh. */
static int coarse_path(r2i2_scene *scene, membrane *mb, int st, double p, const r2i2_mem_newton_settings *set)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  r2i2_log *log = r2i2_scene_log(scene);
  const int levels = c->solver.membrane.coarse_levels;
  double t0 = r2i2_wall_time();
  mb->coarse = (coarse_stats){0};
  mb->coarse.p_bifurcation = NAN;
  r2i2_mesh *prev_mesh = NULL, *cmesh = NULL;
  r2i2_mem *prev = NULL, *cm = NULL;
  r2i2_mem_newton *cq = NULL;
  r2i2_locator *loc = NULL;
  unsigned char *sealed = NULL, *cover = NULL;
  int rc = 0, done = 0;
  R2I2_CALL_GOTO(rc, out, r2i2_locator_create(mesh, &loc));
  for (int k = levels; k >= 1; --k) {
    r2i2_mesh_opts o = c->mesh;
    o.size_max *= ldexp(1.0, k);
    o.size_min *= ldexp(1.0, k);
    for (int b = 0; b < o.nboxes; ++b)
      o.boxes[b].size *= ldexp(1.0, k);
    int mr = r2i2_scene_mesh_layout(scene, &o, &cmesh);
    if (mr == R2I2_LIBRARY || mr == R2I2_GEOMETRY || mr == R2I2_INTERNAL) { /* gmsh could not mesh it so coarse */
      r2i2_log_warn(log, "membrane: nested iteration: the layout does not mesh with element sizes x%g (%s); the load "
                         "path is followed on the case mesh",
                    ldexp(1.0, k), r2i2_error_message());
      r2i2_error_clear();
      goto out;
    }
    R2I2_CALL_GOTO(rc, out, mr);
    free(sealed);
    free(cover);
    sealed = malloc((size_t)cmesh->ntri);
    cover = calloc((size_t)cmesh->ntri, 1);
    R2I2_CHECK_GOTO(rc, out, sealed && cover, R2I2_MEMORY, "cannot allocate a coarse seal pattern");
    seals_on(scene, st, cmesh, loc, sealed);
    r2i2_mem_problem pc;
    double inlet[2];
    R2I2_CALL_GOTO(rc, out, case_problem(scene, cmesh, sealed, cover, inlet, 0, &pc));
    R2I2_CALL_GOTO(rc, out, r2i2_mem_create(&pc, &cm));
    if (prev) {
      R2I2_CALL_GOTO(rc, out, r2i2_mem_take_shape(cm, prev, prev_mesh));
      R2I2_CALL_GOTO(rc, out, smooth_carried(cm, p, c->solver.membrane.coarse_smoothing, &mb->coarse));
    }
    R2I2_CALL_GOTO(rc, out, r2i2_mem_newton_create(cm, &cq));
    r2i2_mem_newton_settings cs = *set;
    cs.note = NULL; /* the coarse path's steps stay out of run.log; its summary line says what it did */
    r2i2_mem_newton_status ns;
    int r = r2i2_mem_newton_solve(cq, p, &cs, &ns);
    if (r == R2I2_NUMERIC || (r == 0 && !ns.converged)) {
      r2i2_log_warn(log, "membrane: nested iteration: level %d (element sizes x%g, %d triangles) did not reach %.6g Pa "
                         "(%s); the load path is followed on the case mesh",
                    k, ldexp(1.0, k), cmesh->ntri, p, r == 0 ? "the path stopped" : r2i2_error_message());
      r2i2_error_clear();
      goto out;
    }
    R2I2_CALL_GOTO(rc, out, r);
    if (k == levels) {
      mb->coarse.path_n = ns.path_n;
      memcpy(mb->coarse.path_p, ns.path_p, sizeof ns.path_p);
      memcpy(mb->coarse.path_v, ns.path_v, sizeof ns.path_v);
    }
    mb->coarse.iterations += ns.iterations;
    mb->coarse.factorizations += ns.factorizations;
    mb->coarse.bifurcations += ns.bifurcations;
    if (!isfinite(mb->coarse.p_bifurcation))
      mb->coarse.p_bifurcation = ns.p_bifurcation;
    r2i2_log_info(log, "membrane: nested iteration: level %d (element sizes x%g: %d triangles, %d unknowns): %s in %d "
                       "load step%s, %d Newton iterations, %d factorisations, %.2f s",
                  k, ldexp(1.0, k), cmesh->ntri, ns.unknowns, k == levels ? "the load path from rest" : "Newton at the stage pressure",
                  ns.load_steps, ns.load_steps == 1 ? "" : "s", ns.iterations, ns.factorizations, ns.t_total);
    r2i2_mem_newton_destroy(&cq);
    r2i2_mem_destroy(&prev);
    r2i2_mesh_destroy(&prev_mesh);
    prev = cm;
    prev_mesh = cmesh;
    cm = NULL;
    cmesh = NULL;
  }
  R2I2_CALL_GOTO(rc, out, r2i2_mem_take_shape(mb->m, prev, prev_mesh));
  R2I2_CALL_GOTO(rc, out, smooth_carried(mb->m, p, c->solver.membrane.coarse_smoothing, &mb->coarse));
  if (mb->coarse.smoothing_steps > 0)
    r2i2_log_info(log, "membrane: nested iteration: the carried shapes smoothed by %ld explicit steps at %.6g Pa "
                       "(%.2f s), residual %.3e on the case mesh before Newton",
                  mb->coarse.smoothing_steps, p, mb->coarse.smoothing_wall, mb->coarse.smoothing_residual);
  done = 1;
out:
  mb->coarse.levels = done ? levels : 0;
  mb->coarse.wall = r2i2_wall_time() - t0;
  r2i2_mem_newton_destroy(&cq);
  r2i2_mem_destroy(&cm);
  r2i2_mem_destroy(&prev);
  r2i2_mesh_destroy(&cmesh);
  r2i2_mesh_destroy(&prev_mesh);
  r2i2_locator_destroy(&loc);
  free(sealed);
  free(cover);
  return rc;
}

/* The quasi-static solver's settings from the case's. */
static void newton_settings(const r2i2_case *c, r2i2_log *log, r2i2_mem_newton_settings *set)
{
  r2i2_mem_newton_settings_default(set);
  set->residual_tol = fmin(set->residual_tol, c->solver.membrane.residual_tol);
  if (c->solver.membrane.increments > 1) /* at least that many load steps from rest */
    set->max_growth = fmin(set->max_growth, pow(1.0 / set->first_fraction, 1.0 / (c->solver.membrane.increments - 1)));
  set->note = log_note;
  set->note_ctx = log;
}

/* run.log's account of a quasi-static solve and its certificate. */
static void report_quasistatic(r2i2_log *log, const r2i2_stage *stage, double p, const r2i2_mem_newton_status *ns,
                               double tol)
{
  r2i2_log_info(log, "membrane: stage '%s' at %.6g Pa (quasi-static, %d unknowns): %s in %d load steps (%d cut), %d "
                     "Newton iterations, %d factorisations (%.3g entries in L), residual %.2e; %.2f s wall: assembly "
                     "%.2f, factorisation %.2f, solves %.2f, eigenvalue %.2f",
                stage->name, p, ns->unknowns, ns->converged ? "converged" : "not converged", ns->load_steps,
                ns->cut_steps, ns->iterations, ns->factorizations, ns->factor_nnz, ns->residual, ns->t_total,
                ns->t_assembly, ns->t_factor, ns->t_solve, ns->t_eigen);
  if (ns->converged && ns->stable)
    r2i2_log_info(log, "membrane: stage '%s': the equilibrium is a stable minimum (the Hessian factors as LL^T; lowest "
                       "eigenvalue %.4g N/m, %.3g of its mean diagonal)",
                  stage->name, ns->lambda_min, ns->lambda_min / ns->lambda_scale);
  else if (ns->converged)
    r2i2_log_warn(log, "membrane: stage '%s': the equilibrium reached is NOT a stable minimum (lowest Hessian "
                       "eigenvalue %.4g N/m); the shape reported is a saddle the real sheets would leave",
                  stage->name, ns->lambda_min);
  else
    r2i2_log_warn(log, "membrane: stage '%s': the quasi-static solver did not reach the stage pressure (residual "
                       "%.2e for tolerance %.2e); the shape is the last equilibrium on the path",
                  stage->name, ns->residual, tol);
}

/* The fill of a stage with `supply` from (p0, v0) along the quasi-static path just solved:
 * the coarse level's load path (its volumes scaled to the case mesh's at the stage
 * pressure) when nesting ran, else the case mesh's own. */
static void supply_fill(const r2i2_case *c, membrane *mb, const r2i2_stage *stage, double p0, double v0)
{
  fill_stats *f = &mb->fill;
  *f = (fill_stats){0};
  const r2i2_mem_newton_status *ns = &mb->nst;
  if (!mb->last_quasistatic || mb->handoff.used || !ns->converged) {
    f->why_not = "the fill follows the quasi-static load path's volumes; this stage's equilibrium came from the "
                 "explicit solver (a transition or a stage the quasi-static solver cannot take)";
    return;
  }
  if (!(stage->pressure > p0)) {
    f->why_not = "the stage does not raise the pressure";
    return;
  }
  const int nested = mb->coarse.levels > 0 && mb->coarse.path_n > 0;
  const int n = nested ? mb->coarse.path_n : ns->path_n;
  double pp[R2I2_NEWTON_PATH_MAX], vv[R2I2_NEWTON_PATH_MAX];
  const double vend = ns->path_n > 0 ? ns->path_v[ns->path_n - 1] : NAN;
  const double scale = nested ? vend / mb->coarse.path_v[n - 1] : 1.0;
  for (int k = 0; k < n; ++k) {
    pp[k] = nested ? mb->coarse.path_p[k] : ns->path_p[k];
    vv[k] = (nested ? mb->coarse.path_v[k] : ns->path_v[k]) * scale;
  }
  const r2i2_tube tube = {stage->tube_length, stage->tube_diameter, stage->gas_viscosity};
  const double rt = 287.05 * r2i2_material_value(&c->materials[R2I2_CARD_ENVIRONMENT], R2I2_ENV_AMBIENT_TEMPERATURE);
  f->conductance = r2i2_tube_conductance(&tube);
  if (r2i2_fill_time(n, pp, vv, p0, v0, stage->pressure, R2I2_P_ATM, f->conductance, R2I2_FILL_FRACTION, rt, &f->r)) {
    f->why_not = "the load path does not describe a fill (no accepted level above the start)";
    return;
  }
  f->reynolds_max = 4.0 * f->r.mass_flow_max / (M_PI * tube.diameter * tube.viscosity);
  f->computed = 1;
}

/* Before a quasi-static solve: the solver on the present model, its settings from the
 * case's, no coarse levels yet. */
static int newton_begin(r2i2_scene *scene, membrane *mb, r2i2_mem_newton_settings *set)
{
  if (!mb->nw)
    R2I2_CALL(r2i2_mem_newton_create(mb->m, &mb->nw));
  newton_settings(r2i2_scene_case(scene), r2i2_scene_log(scene), set);
  mb->coarse.levels = 0;
  return 0;
}

/* The equilibrium at pressure p by Newton with load continuation, its stability
 * certified; the status in the explicit solver's terms for the rest of the physics. */
static int quasistatic_solve(r2i2_scene *scene, membrane *mb, const r2i2_stage *stage, double p, r2i2_mem_status *s)
{
  const r2i2_case *c = r2i2_scene_case(scene);
  r2i2_log *log = r2i2_scene_log(scene);
  r2i2_mem_newton_settings set;
  R2I2_CALL(newton_begin(scene, mb, &set));
  r2i2_mem_newton_status *ns = &mb->nst;
  const int st = (int)(stage - c->stages), carried = mb->carried;
  mb->carried = 0;
  if (c->solver.membrane.coarse_levels > 0 && r2i2_mem_at_rest_flat(mb->m))
    R2I2_CALL(coarse_path(scene, mb, st, p, &set)); /* the case mesh gets the carried shape */
  int rc = r2i2_mem_newton_solve(mb->nw, p, &set, ns);
  if (rc == R2I2_NUMERIC && (mb->coarse.levels > 0 || carried)) { /* from a given shape: the path from rest instead */
    r2i2_log_warn(log, "membrane: stage '%s': %s %s; the load path is followed from rest instead", stage->name,
                  r2i2_error_message(), carried ? "from the sheets' shape after the seal pattern changed" : "on the case mesh");
    r2i2_error_clear();
    const int nested = mb->coarse.levels == 0 && c->solver.membrane.coarse_levels > 0;
    mb->coarse.levels = 0;
    R2I2_CALL(build_solver(scene, mb));
    if (nested)
      R2I2_CALL(coarse_path(scene, mb, st, p, &set));
    R2I2_CALL(r2i2_mem_newton_create(mb->m, &mb->nw));
    rc = r2i2_mem_newton_solve(mb->nw, p, &set, ns);
  }
  if (rc == R2I2_NUMERIC) { /* the path cannot be followed: the explicit solver goes on from its last equilibrium */
    r2i2_log_warn(log, "membrane: stage '%s': %s; the explicit solver takes the stage from there", stage->name,
                  r2i2_error_message());
    r2i2_error_clear();
    rc = 1;
  }
  R2I2_CALL(rc);
  *s = (r2i2_mem_status){ns->converged, !ns->converged, ns->iterations, ns->load_steps, mb->last.time, ns->residual, 0.0};
  if (rc == 1)
    return 1;
  report_quasistatic(log, stage, p, ns, set.residual_tol);
  return 0;
}

/* The end of a transition (the seal pattern changed while inflated) whose dynamics the
 * explicit solver has carried until the sheets are near rest: Newton at the stage
 * pressure from there, the state certified. Returns 1 (the explicit solver goes on to its
 * own tolerances) when Newton cannot finish or finds no stable minimum. */
static int finish_transition(r2i2_scene *scene, membrane *mb, const r2i2_stage *stage, double p, r2i2_mem_status *s)
{
  r2i2_log *log = r2i2_scene_log(scene);
  r2i2_mem_newton_settings set;
  R2I2_CALL(newton_begin(scene, mb, &set));
  r2i2_mem_newton_status *ns = &mb->nst;
  int rc = r2i2_mem_newton_solve(mb->nw, p, &set, ns);
  if (rc == R2I2_NUMERIC || (rc == 0 && !(ns->converged && ns->stable))) {
    r2i2_log_warn(log, "membrane: stage '%s': Newton from the transition's near-rest state %s; the explicit solver "
                       "goes on to its tolerances",
                  stage->name, rc ? r2i2_error_message() : ns->converged ? "found an equilibrium that is not stable" : "did not converge");
    r2i2_error_clear();
    return 1;
  }
  R2I2_CALL(rc);
  *s = (r2i2_mem_status){1, 0, s->steps, 1, s->time, ns->residual, 0.0};
  report_quasistatic(log, stage, p, ns, set.residual_tol);
  return 0;
}

/* The explicit equilibrium's stability by the quasi-static solver's Hessian there. */
static int certify_explicit(r2i2_scene *scene, membrane *mb, const r2i2_stage *stage, double p)
{
  r2i2_log *log = r2i2_scene_log(scene);
  if (!mb->nw)
    R2I2_CALL(r2i2_mem_newton_create(mb->m, &mb->nw));
  r2i2_mem_newton_status *ns = &mb->nst;
  R2I2_CALL(r2i2_mem_newton_certify(mb->nw, p, 30, ns));
  mb->certified = 1;
  if (ns->stable)
    r2i2_log_info(log, "membrane: stage '%s': the explicit equilibrium is a stable minimum (its Hessian factors as "
                       "LL^T; lowest eigenvalue %.4g N/m, %.3g of its mean diagonal; residual %.2e; checked in %.2f s)",
                  stage->name, ns->lambda_min, ns->lambda_min / ns->lambda_scale, ns->residual, ns->t_total);
  else
    r2i2_log_warn(log, "membrane: stage '%s': the explicit solver's rest state is NOT a stable minimum (lowest Hessian "
                       "eigenvalue %.4g N/m): a slower load or solver.membrane.method: quasistatic finds the state the "
                       "sheets would take",
                  stage->name, ns->lambda_min);
  return 0;
}

static int membrane_advance(r2i2_scene *scene, void *content, int st, double t0, double t1, double *t_end)
{
  membrane *mb = content;
  const r2i2_case *c = r2i2_scene_case(scene);
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  const r2i2_stage *stage = &c->stages[st];
  r2i2_log *log = r2i2_scene_log(scene);
  const int cohesive = c->solver.seal.mode == R2I2_SEALMODE_COHESIVE;
  /* quasi-static coupling (cohesive mode, a stage that runs other physics too): every
   * macro-step relaxes to rest at that step's seals and strengths */
  const int qs = cohesive && r2i2_scene_coupled(scene, st, R2I2_PHYS_MEMBRANE);
  /* inflated sheets a vacuum stage has since pressed together: the membrane does not
   * simulate that deflation (the plan skips it under vacuum) and takes them flat */
  const char *pressed = mb->m && r2i2_mem_inflated(mb->m) ? pressed_between(c, mb->rb_stage, st) : NULL;
  if (st != mb->rb_stage) {
    mb->rb_stage = st;
    mb->rb_stage_count = 0;
    mb->start = "continued";
  }
  stage_seals(scene, st, mb->want);
  const int changed = pattern_changed(scene, mb);
  if (changed || pressed) {
    /* the new pattern's solver goes on from the sheets' present state where it can (a
     * released seal unzips into the current shape, a formed one zips the pressed sheets
     * where they are); a seal prescribed between sheets held apart restarts them flat */
    r2i2_mem *old = mb->m;
    mb->m = NULL;
    r2i2_mem_newton_destroy(&mb->nw); /* it refers to the old model */
    int rc = build_solver(scene, mb), took = 0;
    double gap = 0.0, zip = 0.1 * c->mesh.size_min;
    if (rc == 0 && old && pressed) {
      mb->rebuilds++;
      mb->rb_stage_count++;
      r2i2_log_info(log, "membrane: stage '%s': the vacuum of stage '%s' pressed the inflated sheets together; the "
                         "membrane does not simulate that deflation and starts them flat%s",
                    stage->name, pressed, changed ? " with the new seal pattern" : "");
    } else if (rc == 0 && old) {
      mb->rebuilds++;
      mb->rb_stage_count++;
      rc = r2i2_mem_take_state(mb->m, old, mesh, zip, &gap);
      took = rc == 1;
      rc = rc == 1 ? 0 : rc;
      if (took)
        r2i2_log_info(log, "membrane: the seal pattern changed in stage '%s'; the sheets go on from their present "
                           "shape",
                      stage->name);
      else if (rc == 0)
        r2i2_log_warn(log, "membrane: the seal pattern changed in stage '%s' and a new seal lies where the sheets are "
                           "%.3g mm apart (more than %.3g mm: not pressed together); the sheets restart from flat",
                      stage->name, 1e3 * gap, 1e3 * zip);
    }
    mb->start = !old ? "rest" : took ? "carried" : pressed ? "pressed" : "flat";
    r2i2_mem_destroy(&old);
    R2I2_CALL(rc);
    mb->carried = took;
    mb->last = (r2i2_mem_status){0}; /* a new solver starts at pseudo-time 0 */
  }
  r2i2_mem_set_quasi_static(mb->m, qs);
  double p = stage->pressure;
  if (p < 0 && !mb->warned_vacuum) {
    r2i2_log_info(log, "membrane: stage '%s' is under vacuum: the sheets are kept apart by paired-node penalty "
                       "contact (valid while they lie nearly flat on each other)",
                  stage->name);
    mb->warned_vacuum = 1;
  }
  long budget = c->solver.membrane.max_steps - mb->steps;
  R2I2_CHECK(budget > 0, R2I2_NUMERIC, "membrane: the step budget solver.membrane.max_steps = %ld is spent",
             c->solver.membrane.max_steps);
  if (r2i2_mem_cohesive_pairs(mb->m) > 0) /* G_c(T) of this macro-step */
    R2I2_CALL(cohesive_strength(scene, mb, mb->gc, mb->sm));
  double tau0 = mb->last.time, w0 = r2i2_wall_time(), c0 = cpu_time();
  r2i2_mem_status s;
  const char *why_explicit = NULL;
  int newton = c->solver.membrane.method == R2I2_MEMBRANE_QUASISTATIC, transition = 0;
  if (newton) {
    why_explicit = quasistatic_limit(mb, p, &transition);
    newton = why_explicit == NULL;
    transition = transition && c->solver.membrane.handoff_tol > c->solver.membrane.residual_tol;
    if (transition)
      r2i2_log_info(log, "membrane: stage '%s': %s; the explicit solver carries them until the residual and the "
                         "kinetic/internal energy are below solver.membrane.handoff_tol = %.3g, and Newton finishes "
                         "from there",
                    stage->name, why_explicit, c->solver.membrane.handoff_tol);
    else if (why_explicit)
      r2i2_log_info(log, "membrane: stage '%s' is solved by the explicit solver although solver.membrane.method is "
                         "quasistatic: %s",
                    stage->name, why_explicit);
  }
  mb->last_quasistatic = newton;
  mb->certified = 0;
  mb->handoff = (handoff_stats){0};
  mb->fill = (fill_stats){0};
  double p_start = r2i2_mem_held_pressure(mb->m), v_start;
  {
    r2i2_mem_energy e0;
    r2i2_mem_energy_get(mb->m, &e0);
    v_start = e0.volume;
  }
  if (newton) {
    int rq = quasistatic_solve(scene, mb, stage, p, &s);
    R2I2_CALL(rq);
    newton = rq == 0;
    mb->last_quasistatic = newton;
    /* only the target pressure's equilibrium is certified at itself: a path that stopped
     * short carries no stability claim */
    mb->certified = newton && mb->nst.converged;
  }
  if (!newton) {
    const double tol = c->solver.membrane.handoff_tol;
    if (transition)
      r2i2_mem_set_tolerances(mb->m, tol, fmax(tol, c->solver.membrane.energy_tol));
    mb->in_relax = 1;
    int rrc = r2i2_mem_relax(mb->m, p, qs ? 0.0 : t1 - t0, budget, &s);
    mb->in_relax = 0;
    if (transition)
      r2i2_mem_set_tolerances(mb->m, c->solver.membrane.residual_tol, c->solver.membrane.energy_tol);
    R2I2_CALL(rrc);
    if (transition && s.converged) {
      mb->handoff = (handoff_stats){1, s.steps, s.residual, s.energy_ratio, r2i2_wall_time() - w0};
      r2i2_log_info(log, "membrane: stage '%s': the explicit transition is near rest after %ld steps (pseudo-time "
                         "%.4g s, %.2f s wall): residual %.2e, kinetic/internal %.2e",
                    stage->name, s.steps, s.time - tau0, mb->handoff.wall, s.residual, s.energy_ratio);
      int rq = finish_transition(scene, mb, stage, p, &s);
      R2I2_CALL(rq);
      if (rq == 0) {
        newton = 1;
        mb->last_quasistatic = 1;
        mb->certified = 1;
      } else { /* the explicit solver from Newton's last equilibrium, to its own tolerances */
        mb->handoff.used = 0;
        r2i2_mem_status s2;
        mb->in_relax = 1;
        rrc = r2i2_mem_relax(mb->m, p, qs ? 0.0 : t1 - t0 - (s.time - tau0), budget - s.steps, &s2);
        mb->in_relax = 0;
        R2I2_CALL(rrc);
        s2.steps += s.steps;
        s = s2;
      }
    }
  }
  mb->carried = 0;
  double wall = r2i2_wall_time() - w0;
  mb->wall += wall;
  mb->cpu += cpu_time() - c0;
  mb->steps += s.steps;
  mb->last = s;
  double used = newton && !mb->handoff.used ? fmin(t1 - t0, c->solver.membrane.ramp_time) : s.time - tau0;
  if (stage->tube_length > 0) { /* the stage lasts as long as the chamber takes to fill through its tube */
    supply_fill(c, mb, stage, p_start, v_start);
    const fill_stats *f = &mb->fill;
    if (f->computed) {
      used = fmin(t1 - t0, f->r.time);
      r2i2_log_info(log, "membrane: stage '%s': the chamber fills from %.6g Pa to %.6g Pa (%g of the supply's %.6g "
                         "Pa) through the tube (%.4g m long, %.4g mm bore: C = %.4g m^3/(Pa s)) in %.4g s along the "
                         "load path's %d equilibria; peak mass flow %.3g kg/s, Reynolds number %.0f",
                    stage->name, p_start, f->r.p_end, R2I2_FILL_FRACTION, stage->pressure, stage->tube_length,
                    1e3 * stage->tube_diameter, f->conductance, f->r.time,
                    mb->coarse.levels > 0 ? mb->coarse.path_n : mb->nst.path_n, f->r.mass_flow_max, f->reynolds_max);
      if (f->reynolds_max > 2300)
        r2i2_log_warn(log, "membrane: stage '%s': the tube's flow is not laminar at the start (Reynolds number %.0f > "
                           "2300): the Poiseuille fill time is a lower bound",
                      stage->name, f->reynolds_max);
      if (f->r.time > t1 - t0)
        r2i2_log_warn(log, "membrane: stage '%s' ends at its duration %.4g s before the chamber has filled (%.4g s); "
                           "the shape reported is the equilibrium at the full pressure",
                      stage->name, t1 - t0, f->r.time);
    } else
      r2i2_log_info(log, "membrane: stage '%s': no fill time through the supply's tube: %s", stage->name, f->why_not);
  }
  *t_end = t1;
  if (s.converged && stage->until == R2I2_UNTIL_CONVERGED)
    *t_end = qs ? t1 : fmin(t1, t0 + used); /* quasi-static: at rest at the macro-step's end */
  if (!newton)
    r2i2_log_info(log, "membrane: stage '%s' at %.6g Pa: %s after %ld steps (pseudo-time %.4g s, %.2f s wall), "
                       "residual %.2e, kinetic/internal %.2e",
                  stage->name, p, s.converged ? "converged" : "not converged", s.steps, used, wall, s.residual,
                  s.energy_ratio);
  if (c->solver.membrane.increments > 1)
    r2i2_log_info(log, "membrane: stage '%s': %d of %d load increments relaxed", stage->name, s.increments,
                  c->solver.membrane.increments);
  if (!s.converged && (stage->until == R2I2_UNTIL_CONVERGED) && *t_end >= t1 && !newton)
    r2i2_log_warn(log, "membrane: stage '%s' ended before the membrane came to rest (residual %.2e for tolerance "
                       "%.2e, kinetic/internal %.2e for %.2e, pseudo-time %.3g s with a ramp of %.3g s); raise the "
                       "stage duration or solver.membrane.max_steps",
                  stage->name, s.residual, c->solver.membrane.residual_tol, s.energy_ratio,
                  c->solver.membrane.energy_tol, used, c->solver.membrane.ramp_time);
  const int alone = !r2i2_scene_coupled(scene, st, R2I2_PHYS_MEMBRANE);
  if (!newton && alone && s.converged && c->solver.membrane.certify && !quasistatic_limit(mb, p, &(int){0}))
    R2I2_CALL(certify_explicit(scene, mb, stage, p));
  R2I2_CALL(update_positions(mesh, mb));
  int event = 0;
  if (mb->coh_dmg) {
    r2i2_mem_cohesive_damage(mb->m, mb->coh_dmg); /* for the seal's next macro-step */
    event = qs && stage->until == R2I2_UNTIL_RELEASED && s.converged && release_done(scene, mb);
    if (event)
      r2i2_log_info(log, "membrane: stage '%s': every cohesive pair is fully open and no other bonded point is "
                         "left; the shape converged at t = %.6g s: the release is decided by the membrane",
                    stage->name, t1);
  }
  mb->t_last = *t_end;
  if (*t_end >= t1 || s.converged) {
    R2I2_CALL(write_fields(scene, mb, *t_end));
    R2I2_CALL(stage_summary(scene, mb, stage->name, wall));
    R2I2_CALL(r2i2_mem_shape_figure(scene, stage, mb->m, mb->mid, mb->curv));
  }
  return event;
}

static int membrane_write(r2i2_scene *scene, void *content)
{
  membrane *mb = content;
  if (!mb->m)
    return 0;
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  r2i2_summary *s = r2i2_scene_summary(scene);
  r2i2_mem_energy e;
  r2i2_mem_energy_get(mb->m, &e);
  {
    int nch = r2i2_mem_chambers(mb->m);
    double *buf = malloc(5 * ((size_t)nch + 1) * sizeof(double));
    R2I2_CHECK(buf, R2I2_MEMORY, "cannot allocate the summary of %d chambers", nch);
    for (int k = 0; k < nch; ++k) {
      r2i2_mem_chamber ck;
      r2i2_mem_chamber_get(mb->m, k, &ck);
      buf[k] = ck.volume;
      buf[nch + k] = ck.pressure;
      buf[2 * nch + k] = ck.work;
      buf[3 * nch + k] = ck.area;
      buf[4 * nch + k] = ck.isolated;
    }
    int rc = r2i2_summary_int(s, "membrane.chambers.count", nch);
    if (rc == 0)
      rc = r2i2_summary_array(s, "membrane.chambers.volume", nch, buf, "m^3");
    if (rc == 0)
      rc = r2i2_summary_array(s, "membrane.chambers.pressure", nch, buf + nch, "Pa");
    if (rc == 0)
      rc = r2i2_summary_array(s, "membrane.chambers.pressure_work", nch, buf + 2 * nch, "J");
    if (rc == 0)
      rc = r2i2_summary_array(s, "membrane.chambers.area", nch, buf + 3 * nch, "m^2");
    if (rc == 0)
      rc = r2i2_summary_array(s, "membrane.chambers.isolated", nch, buf + 4 * nch, "1");
    free(buf);
    R2I2_CALL(rc);
    R2I2_CALL(r2i2_summary_string(s, "membrane.chambers.meaning",
                                  "per chamber (the cell field 'chamber' numbers them; -1 = sealed): volume, gauge "
                                  "pressure, pressure work; isolated = 1: not fed by the inlet (an empty pocket, "
                                  "reported at -p_atm)"));
  }
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.pressure_work", e.pressure_work, "J"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.strain", e.strain_energy, "J"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.bending", e.bending_energy, "J"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.contact", e.contact_energy, "J"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.kinetic", e.kinetic_energy, "J"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.energy.dissipated", e.dissipated, "J"));
  if (r2i2_mem_cohesive_pairs(mb->m) > 0) {
    R2I2_CALL(r2i2_summary_number(s, "membrane.energy.cohesive", e.cohesive_energy, "J"));
    R2I2_CALL(r2i2_summary_number(s, "membrane.energy.cohesive_dissipated", e.cohesive_dissipated, "J"));
    R2I2_CALL(r2i2_summary_int(s, "membrane.cohesive.pairs", r2i2_mem_cohesive_pairs(mb->m)));
    R2I2_CALL(r2i2_summary_int(s, "membrane.cohesive.open_triangles", r2i2_mem_cohesive_open(mb->m)));
  }
  if (r2i2_scene_case(scene)->solver.seal.mode == R2I2_SEALMODE_COHESIVE)
    R2I2_CALL(r2i2_summary_int(s, "membrane.rebuilds", mb->rebuilds));
  R2I2_CALL(energy_balance(s, mb, &e, "membrane.energy.balance_error", "membrane.energy.balance_note"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.stable_step", r2i2_mem_stable_step(mb->m), "s"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.step", r2i2_mem_step(mb->m), "s"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.added_mass", r2i2_mem_added_mass(mb->m), "1"));
  R2I2_CALL(r2i2_summary_int(s, "membrane.elements", r2i2_mem_triangles(mb->m)));
  R2I2_CALL(r2i2_summary_int(s, "membrane.hinges", r2i2_mem_hinges(mb->m)));
  R2I2_CALL(r2i2_summary_int(s, "membrane.steps", mb->steps));
  R2I2_CALL(r2i2_summary_number(s, "membrane.wall_time", mb->wall, "s"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.cpu_time", mb->cpu, "s"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.triangle_steps_per_second",
                                mb->wall > 0 ? (double)mb->steps * r2i2_mem_triangles(mb->m) / mb->wall : 0.0,
                                "1/s"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.triangle_steps_per_cpu_second",
                                mb->cpu > 0 ? (double)mb->steps * r2i2_mem_triangles(mb->m) / mb->cpu : 0.0,
                                "1/s"));
  R2I2_CALL(r2i2_summary_bool(s, "membrane.converged", mb->last.converged));
  R2I2_CALL(r2i2_summary_string(s, "membrane.method", method_name(mb)));
  if (mb->certified) {
    R2I2_CALL(r2i2_summary_bool(s, "membrane.stable", mb->nst.stable));
    R2I2_CALL(r2i2_summary_number(s, "membrane.lowest_eigenvalue", mb->nst.lambda_min, "N/m"));
  }

  R2I2_CALL(r2i2_summary_string(s, "membrane.displacement_field",
                                "fields.h5 'displacement' is the mid-surface (mean of the two sheets); "
                                "'displacement_top' and 'displacement_bottom' are the sheets"));
  /* the shape measures of the last state, and which stage left it */
  R2I2_CALL(shape_measures(scene, mb, NULL));
  R2I2_CALL(r2i2_summary_string(s, "membrane.stage", mb->shape_stage[0] ? mb->shape_stage : "none"));
  R2I2_CALL(r2i2_summary_string(s, "membrane.stage_meaning",
                                "the stage whose end state membrane.* (volume, bend angle, twist, curvature) reports; "
                                "stages.NAME.membrane.* has every stage's"));
  R2I2_CALL(r2i2_summary_string(s, "membrane.bend_angle.meaning",
                                "included: angle between the two end arms (180 straight); deflection = 180 - "
                                "included (0 straight); axis_*: the same from the fitted bend axis; arm_turn: the "
                                "larger turn of an end arm along its length"));
  R2I2_CALL(r2i2_summary_string(s, "membrane.twist_angle_meaning",
                                "twist_angle: angle between the transverse directions of the end arms (0 untwisted); "
                                "twist_angle_signed: the same, > 0 right-handed about the axis from the end at the "
                                "smallest planar x to the other"));
  r2i2_bend_measure bm;
  if (r2i2_mem_bend_measure(mesh->nnodes, mesh->xy, mb->mid, &bm) == 0)
    r2i2_log_info(r2i2_scene_log(scene), "membrane: final shape (stage '%s'): bend angle %.2f deg included (%.2f deg "
                  "deflection), twist %+.2f deg (right-handed about +x when > 0)",
                  mb->shape_stage[0] ? mb->shape_stage : "none", bm.included, bm.deflection, bm.twist_signed);
  double *s1 = mb->cell;
  double smax = -INFINITY, smin = INFINITY;
  r2i2_mem_stresses(mb->m, 0, s1, NULL, NULL);
  for (int t = 0; t < mesh->ntri; ++t)
    smax = fmax(smax, s1[t]);
  r2i2_mem_stresses(mb->m, 0, NULL, s1, NULL);
  for (int t = 0; t < mesh->ntri; ++t)
    smin = fmin(smin, s1[t]);
  R2I2_CALL(r2i2_summary_number(s, "membrane.stress.max_principal", smax, "Pa"));
  R2I2_CALL(r2i2_summary_number(s, "membrane.stress.min_principal", smin, "Pa"));
  r2i2_mem_stresses(mb->m, 0, NULL, NULL, s1);
  double wa = 0, at = 0;
  for (int t = 0; t < mesh->ntri; ++t) {
    const int *n = &mesh->tri[3 * t];
    double ar = 0.5 * fabs((mesh->xy[2 * n[1]] - mesh->xy[2 * n[0]]) * (mesh->xy[2 * n[2] + 1] - mesh->xy[2 * n[0] + 1]) -
                           (mesh->xy[2 * n[2]] - mesh->xy[2 * n[0]]) * (mesh->xy[2 * n[1] + 1] - mesh->xy[2 * n[0] + 1]));
    at += ar;
    wa += s1[t] > 0 ? ar : 0.0;
  }
  R2I2_CALL(r2i2_summary_number(s, "membrane.wrinkled_area_fraction", at > 0 ? wa / at : 0.0, "1"));
  /* history */
  char path[1200];
  const double *rows;
  int nrow = r2i2_mem_history(mb->m, &rows);
  static const char *const names[] = {"step", "time", "pressure", "residual", "energy_ratio"};
  static const char *const units[] = {"1", "s", "Pa", "1", "1"};
  r2i2_csv *csv = NULL;
  R2I2_CALL(r2i2_csv_open(r2i2_scene_path(scene, "membrane_history.csv", path, sizeof path), 5, names, units, &csv));
  int rc = 0;
  for (int i = 0; i < nrow && rc == 0; ++i)
    rc = r2i2_csv_row(csv, &rows[5 * i]);
  int rc2 = r2i2_csv_close(&csv);
  R2I2_CALL(rc);
  R2I2_CALL(rc2);
  return 0;
}

/* Checkpoint: the solver (if built) with its seal pattern and state, and the totals. */
static int membrane_ckpt_write(r2i2_scene *scene, void *content, r2i2_ckpt_out *o)
{
  membrane *mb = content;
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->m != NULL));
  if (mb->m) {
    R2I2_CALL(r2i2_ckpt_put(o, mb->sealed, (size_t)mesh->ntri));
    size_t n = r2i2_mem_state_size(mb->m);
    double *b = malloc(n * sizeof *b);
    R2I2_CHECK(b, R2I2_MEMORY, "cannot allocate the membrane checkpoint (%zu values)", n);
    r2i2_mem_state_get(mb->m, mb->in_relax && r2i2_scene_in_poll(scene), b);
    int rc = r2i2_ckpt_put_doubles(o, b, n);
    free(b);
    R2I2_CALL(rc);
  }
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->steps));
  R2I2_CALL(r2i2_ckpt_put_f64(o, mb->wall));
  R2I2_CALL(r2i2_ckpt_put_f64(o, mb->cpu));
  R2I2_CALL(r2i2_ckpt_put_f64(o, mb->t_last));
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->fields_at_last));
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->warned_vacuum));
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->rebuilds));
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->rb_stage));
  R2I2_CALL(r2i2_ckpt_put_i64(o, mb->rb_stage_count));
  return r2i2_ckpt_put(o, &mb->last, sizeof mb->last);
}

static int membrane_ckpt_read(r2i2_scene *scene, void *content, r2i2_ckpt_in *in)
{
  membrane *mb = content;
  const r2i2_mesh *mesh = r2i2_scene_mesh(scene);
  int64_t has, v;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &has, "the membrane"));
  if (has) {
    R2I2_CALL(r2i2_ckpt_get(in, mb->want, (size_t)mesh->ntri, "the membrane's seal pattern"));
    R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane state"));
    in->pos -= sizeof v;
    R2I2_CHECK(v > 0 && (uint64_t)v <= (in->len - in->pos) / sizeof(double), R2I2_CASE,
               "checkpoint '%s': the membrane state has an impossible length %lld", in->file, (long long)v);
    size_t n = (size_t)v;
    double *b = malloc(n * sizeof *b);
    R2I2_CHECK(b, R2I2_MEMORY, "cannot allocate the membrane checkpoint (%zu values)", n);
    int rc = r2i2_ckpt_get_doubles(in, b, n, "the membrane state");
    if (rc == 0) {
      int64_t steps;
      size_t pos = in->pos;
      rc = r2i2_ckpt_get_i64(in, &steps, "the membrane steps");
      in->pos = pos;
      mb->steps = (long)steps;
    }
    if (rc == 0)
      rc = build_solver(scene, mb);
    if (rc == 0)
      rc = r2i2_mem_state_set(mb->m, b, n);
    free(b);
    R2I2_CALL(rc);
  }
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane steps"));
  mb->steps = (long)v;
  R2I2_CALL(r2i2_ckpt_get_f64(in, &mb->wall, "the membrane wall time"));
  R2I2_CALL(r2i2_ckpt_get_f64(in, &mb->cpu, "the membrane CPU time"));
  R2I2_CALL(r2i2_ckpt_get_f64(in, &mb->t_last, "the membrane time"));
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane flags"));
  mb->fields_at_last = (int)v;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane flags"));
  mb->warned_vacuum = (int)v;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane rebuilds"));
  mb->rebuilds = (int)v;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane rebuilds"));
  mb->rb_stage = (int)v;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &v, "the membrane rebuilds"));
  mb->rb_stage_count = (int)v;
  R2I2_CALL(r2i2_ckpt_get(in, &mb->last, sizeof mb->last, "the membrane status"));
  if (mb->m)
    update_positions(mesh, mb);
  return 0;
}

const r2i2_physics_ops r2i2_membrane_ops = {
    .name = "membrane",
    .summary = "membrane inflation of the two sheets (explicit or quasi-static)",
    .plan = r2i2_membrane_plan,
    .setup = membrane_setup,
    .advance = membrane_advance,
    .write = membrane_write,
    .destroy = membrane_destroy,
    .checkpoint_write = membrane_ckpt_write,
    .checkpoint_read = membrane_ckpt_read,
};
