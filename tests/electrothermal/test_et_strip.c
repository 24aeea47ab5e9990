/* Accuracy per unknown of the `sheet` model on the heat-strip geometry (DESIGN.md
 * section 6 has no closed form for a strip of finite length): the 60 mm square with the
 * 30 x 4 mm strip at 1.5 W, h = 10 W/m^2K per face, no radiation, insulated outline,
 * tcr 0, at steady state, on uniform meshes of 1, 0.5 and 0.25 mm. Two quantities: T at
 * the strip centre (the probe r2i2_et_probe at (0, 0), a quadratic fitted to the patch)
 * and the mean temperature over the heater. The mean must converge at second order: the
 * differences between successive meshes fall by about 4 (3 to 6.5 on unstructured,
 * non-nested meshes; measured 3.7); the centre at least as fast (measured 10). Against
 * the Richardson extrapolation (order 2) of the 0.5 and 0.25 mm values, the 0.5 mm mesh
 * must be within 0.08 K at the centre (measured 0.04 K; the lumped matrices of earlier
 * versions were 0.66 K low in the nodal peak there, and linear interpolation to (0, 0)
 * costs another 0.5 K) and within 0.8 K in the mean (measured 0.57 K). Then P2 elements
 * (solver.electrothermal.order 2) at 2 and 1 mm against that extrapolation (below). */
#include "check.h"
#include "et_fixture.h"

static const char *const yaml =
    "schema: 1\nname: strip\ngeometry:\n  units: mm\n"
    "  outline: {shape: rectangle, size: [60, 60], seal_width: 5 mm}\n"
    "  heaters:\n"
    "    - name: strip\n      side: top\n      shape: strip\n      from: [-15, 0]\n      to: [15, 0]\n      width: 4 mm\n"
    "      electrodes:\n        - {name: w, segment: [[-15, -2], [-15, 2]]}\n"
    "        - {name: e, segment: [[15, -2], [15, 2]]}\n"
    "materials:\n  overrides:\n"
    "    heater: {tcr: 0 1/K, emissivity: 0}\n    sheet: {emissivity: 0}\n"
    "    environment: {convection_edge: 0 W/m^2/K}\n"
    "stages:\n  - {name: heat, pressure: -80 kPa, heaters: {strip: 1.5 W}, duration: 1 s}\n"
    "outputs: [temperature]\n";

/* P1 value of the node field T at (px, py). */
static double at_point(const r2i2_mesh *m, const double *T, double px, double py)
{
  for (int t = 0; t < m->ntri; ++t) {
    const int *v = &m->tri[3 * t];
    double x0 = m->xy[2 * v[0]], y0 = m->xy[2 * v[0] + 1];
    double x1 = m->xy[2 * v[1]] - x0, y1 = m->xy[2 * v[1] + 1] - y0;
    double x2 = m->xy[2 * v[2]] - x0, y2 = m->xy[2 * v[2] + 1] - y0;
    double d = x1 * y2 - x2 * y1, qx = px - x0, qy = py - y0;
    double l1 = (qx * y2 - x2 * qy) / d, l2 = (x1 * qy - qx * y1) / d;
    if (l1 >= -1e-12 && l2 >= -1e-12 && l1 + l2 <= 1 + 1e-12)
      return (1 - l1 - l2) * T[v[0]] + l1 * T[v[1]] + l2 * T[v[2]];
  }
  return NAN;
}

static void strip(double h_mm, int order, double *centre, double *mean)
{
  et_fix f;
  *centre = *mean = NAN;
  CHECK_OK(et_fix_open_uniform(&f, yaml, h_mm, order));
  if (f.et) {
    CHECK_OK(r2i2_et_steady(f.et, 0));
    const double *T = r2i2_et_temperature(f.et);
    double area = 0, sum = 0;
    for (int t = 0; t < f.m->ntri; ++t) {
      if (f.m->heater_top[t] < 0)
        continue;
      const int *v = &f.m->tri[3 * t];
      const double *p = f.m->xy;
      double a = 0.5 * ((p[2 * v[1]] - p[2 * v[0]]) * (p[2 * v[2] + 1] - p[2 * v[0] + 1]) -
                        (p[2 * v[2]] - p[2 * v[0]]) * (p[2 * v[1] + 1] - p[2 * v[0] + 1]));
      area += a;
      /* the mean of the field over the triangle: the vertices' mean (P1), the edge
       * middles' (P2: sampled by the probe there) */
      if (order == 2) {
        double e = 0, val;
        for (int k = 0; k < 3; ++k) {
          const int a0 = v[k], a1 = v[(k + 1) % 3];
          CHECK_OK(r2i2_et_probe(f.et, 0.5 * (p[2 * a0] + p[2 * a1]), 0.5 * (p[2 * a0 + 1] + p[2 * a1 + 1]), &val));
          e += val;
        }
        sum += a * e / 3;
      } else {
        sum += a * (T[v[0]] + T[v[1]] + T[v[2]]) / 3;
      }
    }
    double linear = at_point(f.m, T, 0, 0);
    CHECK_OK(r2i2_et_probe(f.et, 0, 0, centre));
    printf("  T(0, 0) by linear interpolation %.6f K, by the probe (quadratic patch fit) %.6f K\n", linear, *centre);
    *mean = sum / area;
    printf("P%d, h = %.3g mm: %d nodes, T(0, 0) = %.6f K, heater mean %.6f K\n", order, h_mm, f.m->nnodes, *centre,
           *mean);
  }
  et_fix_close(&f);
}

int main(void)
{
  const double h[3] = {1, 0.5, 0.25};
  double c[3], m[3];
  for (int k = 0; k < 3; ++k)
    strip(h[k], 1, &c[k], &m[k]);
  double rc = (c[1] - c[0]) / (c[2] - c[1]), rm = (m[1] - m[0]) / (m[2] - m[1]);
  double cx = c[2] + (c[2] - c[1]) / 3, mx = m[2] + (m[2] - m[1]) / 3; /* Richardson, order 2 */
  printf("difference ratios: T(0, 0) %.3f, heater mean %.3f\n", rc, rm);
  printf("Richardson: T(0, 0) %.6f K (0.5 mm off by %.4f K), heater mean %.6f K (0.5 mm off by %.4f K)\n", cx,
         cx - c[1], mx, mx - m[1]);
  CHECK(rc > 3.0);
  CHECK(rm > 3.0 && rm < 6.5);
  CHECK(fabs(cx - c[1]) < 0.08);
  CHECK(fabs(mx - m[1]) < 0.8);
  /* P2 at 2 and 1 mm against the same extrapolation: at 1 mm (4 440 nodes, 17 k dofs)
   * within 0.02 K at the centre and 0.05 K in the mean (measured 0.0015 and 0.021 K, the
   * extrapolation itself being good to ~0.01 K), and the mean's error falling by more
   * than 4 from 2 mm (measured 7.6, third order) */
  double ec[2], em[2];
  for (int k = 0; k < 2; ++k) {
    double c2, m2;
    strip(2.0 / (1 + k), 2, &c2, &m2);
    ec[k] = c2 - cx;
    em[k] = m2 - mx;
    printf("P2 at %g mm: T(0, 0) off by %.4f K, heater mean off by %.4f K\n", 2.0 / (1 + k), ec[k], em[k]);
  }
  CHECK(fabs(ec[1]) < 0.02 && fabs(em[1]) < 0.05);
  CHECK(fabs(em[0]) > 4 * fabs(em[1]));
  return check_result("test_et_strip");
}
