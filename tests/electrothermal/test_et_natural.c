/* Natural convection from the faces (solver.electrothermal.convection: natural).
 * A 60 mm square whose whole area is a heater (uniform Joule source), air at 300 K:
 * 1. Unit: h of the top and bottom face at 400 K against the hand value of the
 *    correlation (film 350 K is a point of the card's Incropera table, so no
 *    interpolation): k 0.0300 W/m K, nu = 2.082e-5 / 0.9950 = 2.09246e-5 m^2/s,
 *    alpha = nu / 0.700 = 2.98923e-5 m^2/s, L = A/P = 3600 / 240 mm = 15 mm,
 *    Ra = 9.80665 / 350 * 100 * 0.015^3 / (nu alpha) = 15118.5, Ra^(1/4) = 11.0886,
 *    h_up = 0.54 * 11.0886 * 0.0300 / 0.015 = 11.9757 W/m^2 K, h_down = 5.98785.
 *    dh/dT against a central difference (also in the regularised band |dT| < 0.1 K and
 *    for a surface colder than the air), h(Ta) = 0, and the role swap when cooled
 *    (a cooled top face has the heated bottom face's coefficient 0.27 and vice versa).
 * 2. Lumped, 8 W: the steady rise from P = A (h_up(theta) + h_down(theta)) theta + Hr theta
 *    solved here with GSL's Brent root finder (h from this file's own evaluation of the
 *    correlation on the card's tables), within 0.5 %.
 * 3. Lumped transient against GSL odeiv2 (rk8pd, rtol 1e-12) of C theta' = P - Q(theta)
 *    at 10, 40, 120 s, within 0.5 %.
 * 4. The `sheet` model of the same square (no radiation, no edge loss: spatially uniform)
 *    against the `lumped` model at 40 s and 150 s, every node within 0.5 %; its steady
 *    Newton solve against the lumped model at 3000 s within 1e-6.
 * 5. Input errors: an unknown face key, an unknown convection kind, and an environment
 *    card without the air tables. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <sys/stat.h>

#include "check.h"
#include "et_fixture.h"

#define YAML_HEAD                                                                                              \
  "schema: 1\nname: natural\ngeometry:\n  units: mm\n"                                                         \
  "  outline: {shape: rectangle, size: [60, 60], seal_width: 5 mm}\n"                                           \
  "  heaters:\n"                                                                                               \
  "    - name: sq\n      side: top\n      shape: rectangle\n      size: [60, 60]\n"                            \
  "      electrodes:\n        - {name: w, segment: [[-30, -30], [-30, 30]]}\n"                                 \
  "        - {name: e, segment: [[30, -30], [30, 30]]}\n"                                                      \
  "mesh: {size_max: 10 mm, size_min: 10 mm}\n"                                                                 \
  "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {sq: 8 W}, duration: 3000 s}\n"                      \
  "outputs: [temperature]\n"

static const char *const yaml = YAML_HEAD
    "materials:\n  overrides:\n    heater: {tcr: 0 1/K}\n"
    "    environment: {ambient_temperature: 300 K, convection_edge: 0 W/m^2/K}\n"
    "solver:\n  electrothermal: {fidelity: lumped, convection: natural, rtol: 1e-9, atol: 1e-7 K}\n";

/* no radiation: sheet and lumped then solve the same equation */
static const char *const uniform_yaml = YAML_HEAD
    "materials:\n  overrides:\n    heater: {tcr: 0 1/K, emissivity: 0}\n    sheet: {emissivity: 0}\n"
    "    environment: {ambient_temperature: 300 K, convection_edge: 0 W/m^2/K}\n"
    "solver:\n  electrothermal: {fidelity: lumped, convection: {top: natural, bottom: natural}, rtol: 1e-8, "
    "atol: 1e-6 K}\n";

/* The test's own correlation on the card's tables. */
typedef struct {
  const r2i2_property *air[4];
  double ta, L, A, Hr, P, C;
} model;

static double interp(const r2i2_property *p, double x)
{
  if (x <= p->x[0])
    return p->y[0];
  for (int k = 0; k + 1 < p->ntable; ++k)
    if (x <= p->x[k + 1])
      return p->y[k] + (p->y[k + 1] - p->y[k]) * (x - p->x[k]) / (p->x[k + 1] - p->x[k]);
  return p->y[p->ntable - 1];
}

static double h_nat(const model *md, double c, double th)
{
  double tf = md->ta + 0.5 * th, k = interp(md->air[0], tf);
  double nu = interp(md->air[1], tf) / interp(md->air[2], tf), alpha = nu / interp(md->air[3], tf);
  double ra = 9.80665 / tf * fabs(th) * md->L * md->L * md->L / (nu * alpha);
  return c * pow(ra, 0.25) * k / md->L;
}

static double loss(const model *md, double th)
{
  return md->A * (h_nat(md, 0.54, th) + h_nat(md, 0.27, th)) * th + md->Hr * th;
}

static double balance(double th, void *p) { return ((const model *)p)->P - loss(p, th); }

static int ode(double t, const double y[], double dy[], void *p)
{
  (void)t;
  const model *md = p;
  dy[0] = (md->P - loss(md, y[0])) / md->C;
  return GSL_SUCCESS;
}

static double run_to(et_fix *f, double *t, double t1)
{
  double t_end;
  CHECK_OK(r2i2_et_advance(f->et, 0, *t, t1, &t_end));
  *t = t_end;
  return r2i2_et_temperature(f->et)[0];
}

static void unit_checks(et_fix *f)
{
  double ta = 300, h, dh;
  CHECK_REL(r2i2_et_convection_length(f->et), 0.015, 1e-12);
  CHECK_OK(r2i2_et_face_h(f->et, 0, 400, &h, NULL));
  printf("h_up(400 K) = %.6f W/m^2K (hand 11.9757)\n", h);
  CHECK_REL(h, 11.9757, 2e-5);
  CHECK_OK(r2i2_et_face_h(f->et, 1, 400, &h, NULL));
  printf("h_down(400 K) = %.6f W/m^2K (hand 5.98785)\n", h);
  CHECK_REL(h, 5.98785, 2e-5);
  /* cooled faces swap: top face 50 K below air has 0.27, bottom 0.54 (same film) */
  double ht, hb;
  CHECK_OK(r2i2_et_face_h(f->et, 0, ta - 50, &ht, NULL));
  CHECK_OK(r2i2_et_face_h(f->et, 1, ta - 50, &hb, NULL));
  printf("cooled by 50 K: h_top %.6f, h_bottom %.6f\n", ht, hb);
  CHECK_REL(ht / hb, 0.5, 1e-12);
  CHECK_OK(r2i2_et_face_h(f->et, 0, ta, &h, NULL));
  CHECK(h == 0);
  /* the analytic derivative against central differences (away from table points) */
  const double temps[] = {380, 312.3, 300.05, 299.97, 262};
  for (int face = 0; face < 2; ++face)
    for (size_t k = 0; k < sizeof temps / sizeof temps[0]; ++k) {
      double T = temps[k], e = 1e-6 * fmax(1e-3, fabs(T - ta)), hp, hm;
      CHECK_OK(r2i2_et_face_h(f->et, face, T, &h, &dh));
      CHECK_OK(r2i2_et_face_h(f->et, face, T + e, &hp, NULL));
      CHECK_OK(r2i2_et_face_h(f->et, face, T - e, &hm, NULL));
      double fd = (hp - hm) / (2 * e);
      printf("face %d T %.2f: h %.6g dh/dT %.8g (difference %.8g)\n", face, T, h, dh, fd);
      CHECK_REL(dh, fd, 1e-6);
    }
  /* the regularised band joins the power law continuously at 0.1 K */
  double hi, lo;
  CHECK_OK(r2i2_et_face_h(f->et, 0, ta + 0.1 + 1e-9, &hi, NULL));
  CHECK_OK(r2i2_et_face_h(f->et, 0, ta + 0.1 - 1e-9, &lo, NULL));
  CHECK_REL(lo, hi, 1e-7);
}

static void lumped_checks(et_fix *f)
{
  const r2i2_material *sh = &f->c->materials[R2I2_CARD_SHEET], *ht = &f->c->materials[R2I2_CARD_HEATER],
                      *env = &f->c->materials[R2I2_CARD_ENVIRONMENT];
  model md = {{r2i2_material_prop(env, R2I2_ENV_AIR_CONDUCTIVITY), r2i2_material_prop(env, R2I2_ENV_AIR_VISCOSITY),
               r2i2_material_prop(env, R2I2_ENV_AIR_DENSITY), r2i2_material_prop(env, R2I2_ENV_AIR_PRANDTL)},
              300.0, 0.015, 3.6e-3, 0, 8.0, 0};
  md.Hr = md.A * 4 * 5.670374419e-8 * pow(md.ta, 3) *
          (r2i2_material_value(ht, R2I2_HEATER_EMISSIVITY) + r2i2_material_value(sh, R2I2_SHEET_EMISSIVITY));
  md.C = md.A * (2 * r2i2_material_value(sh, R2I2_SHEET_DENSITY) * r2i2_material_value(sh, R2I2_SHEET_SPECIFIC_HEAT) *
                     r2i2_material_value(sh, R2I2_SHEET_THICKNESS) +
                 r2i2_material_value(ht, R2I2_HEATER_AREAL_MASS) * r2i2_material_value(ht, R2I2_HEATER_SPECIFIC_HEAT));
  /* steady state: Brent on [1, 1000] K */
  gsl_function F = {balance, &md};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, 1.0, 1000.0);
  double root = 0;
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s);
    root = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, 1e-13) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  /* the transient with odeiv2 */
  gsl_odeiv2_system sys = {ode, NULL, 1, &md};
  gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-12, 1e-12);
  double y[1] = {0}, tg = 0, t = 0;
  const double times[] = {10, 40, 120};
  for (int k = 0; k < 3; ++k) {
    CHECK(gsl_odeiv2_driver_apply(d, &tg, times[k], y) == GSL_SUCCESS);
    double th = run_to(f, &t, times[k]) - md.ta;
    printf("t = %g s: theta %.8g K, odeiv2 %.8g K (rel %.2e)\n", times[k], th, y[0], th / y[0] - 1);
    CHECK_REL(th, y[0], 5e-3);
  }
  gsl_odeiv2_driver_free(d);
  double th = run_to(f, &t, 3000) - md.ta;
  printf("steady: theta %.8g K after 3000 s, Brent %.8g K (rel %.2e); h_up %.4g, h_down %.4g W/m^2K\n", th, root,
         th / root - 1, h_nat(&md, 0.54, root), h_nat(&md, 0.27, root));
  CHECK_REL(th, root, 5e-3);
}

static void sheet_vs_lumped(void)
{
  et_fix fl, fs;
  const char *sets[] = {"solver.electrothermal.fidelity=sheet"};
  CHECK_OK(et_fix_open(&fl, uniform_yaml, 0, NULL));
  CHECK_OK(et_fix_open(&fs, uniform_yaml, 1, sets));
  if (fl.et && fs.et) {
    double tl = 0, tsh = 0;
    const double times[] = {40, 150};
    for (int k = 0; k < 2; ++k) {
      double thl = run_to(&fl, &tl, times[k]) - 300, worst = 0;
      run_to(&fs, &tsh, times[k]);
      for (int i = 0; i < r2i2_et_nnodes(fs.et); ++i)
        worst = fmax(worst, fabs(r2i2_et_temperature(fs.et)[i] - 300 - thl) / thl);
      printf("t = %g s: lumped theta %.8g K; sheet, worst node rel. difference %.2e (%d nodes)\n", times[k], thl,
             worst, r2i2_et_nnodes(fs.et));
      CHECK(worst < 5e-3);
    }
    /* the steady Newton solve of the sheet model (dh/dT in its matrix) against the
     * lumped model integrated to steady state (3000 s = 20 time constants) */
    double thl = run_to(&fl, &tl, 3000) - 300, worst = 0;
    CHECK_OK(r2i2_et_steady(fs.et, 0));
    for (int i = 0; i < r2i2_et_nnodes(fs.et); ++i)
      worst = fmax(worst, fabs(r2i2_et_temperature(fs.et)[i] - 300 - thl) / thl);
    printf("steady: lumped theta %.8g K; sheet steady solve, worst node rel. difference %.2e\n", thl, worst);
    CHECK(worst < 1e-6);
  }
  et_fix_close(&fl);
  et_fix_close(&fs);
}

static void input_errors(void)
{
  et_fix f;
  CHECK_FAILS(et_fix_open(&f, YAML_HEAD "solver:\n  electrothermal: {convection: {top: natural, side: natural}}\n", 0,
                          NULL),
              R2I2_CASE, "unknown key 'solver.electrothermal.convection.side'; allowed here: top, bottom");
  et_fix_close(&f);
  const char *bad_kind[] = {"solver.electrothermal.convection=warm"};
  CHECK_FAILS(et_fix_open(&f, yaml, 1, bad_kind), R2I2_CASE, "warm");
  et_fix_close(&f);
  /* an environment card of the case folder without the air tables */
  char dir[64] = "/tmp/r2i2-etn-XXXXXX", path[160];
  if (!mkdtemp(dir)) {
    CHECK(0);
    return;
  }
  snprintf(path, sizeof path, "%s/materials", dir);
  mkdir(path, 0700);
  snprintf(path, sizeof path, "%s/materials/bare-air.yaml", dir);
  FILE *out = fopen(path, "w");
  CHECK(out != NULL);
  if (!out)
    return;
  fputs("schema: 1\nname: bare-air\nkind: environment\ndescription: no air tables\nproperties:\n"
        "  ambient_temperature: {value: 300 K, source: test}\n  convection_top: {value: 10 W/m^2/K, source: test}\n"
        "  convection_bottom: {value: 10 W/m^2/K, source: test}\n  convection_edge: {value: 10 W/m^2/K, source: test}\n",
        out);
  fclose(out);
  char cpath[160];
  snprintf(cpath, sizeof cpath, "%s/case.yaml", dir);
  out = fopen(cpath, "w");
  if (out) {
    fputs(YAML_HEAD "materials: {environment: bare-air}\nsolver:\n  electrothermal: {convection: {top: natural}}\n",
          out);
    fclose(out);
  }
  r2i2_case *c = NULL;
  r2i2_mesh *m = NULL;
  r2i2_et *et = NULL;
  CHECK_OK(r2i2_case_load(dir, 0, NULL, NULL, &c));
  if (c) {
    CHECK(c->solver.thermal.convection[0] == R2I2_CONVECTION_NATURAL &&
          c->solver.thermal.convection[1] == R2I2_CONVECTION_CONSTANT);
    CHECK_OK(r2i2_mesh_generate(&c->layout, &c->mesh, NULL, &m));
    if (m)
      CHECK_FAILS(r2i2_et_create(c, m, NULL, &et), R2I2_CASE, "'air_conductivity' is missing");
  }
  r2i2_et_destroy(&et);
  r2i2_mesh_destroy(&m);
  r2i2_case_destroy(&c);
  remove(path);
  remove(cpath);
  snprintf(path, sizeof path, "%s/materials", dir);
  rmdir(path);
  rmdir(dir);
}

int main(void)
{
  et_fix f;
  CHECK_OK(et_fix_open(&f, yaml, 0, NULL));
  if (f.et) {
    unit_checks(&f);
    lumped_checks(&f);
  }
  et_fix_close(&f);
  sheet_vs_lumped();
  input_errors();
  return check_result("test_et_natural");
}
