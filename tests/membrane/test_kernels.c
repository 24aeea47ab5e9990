/* Membrane kernels against exact values: a rigid rotation carries no force, a uniform
 * stretch gives the analytic St Venant-Kirchhoff stress and balanced interior nodes
 * (patch test), and every force is minus the gradient of its energy (central finite
 * differences, error O(eps^2)). */
#include "check.h"
#include "physics/membrane/kernels.h"
#include "physics/membrane/solver.h"
#include "meshes.h"

static void grads(const double X[3][2], double b[3][2], double *area)
{
  double a2 = (X[1][0] - X[0][0]) * (X[2][1] - X[0][1]) - (X[2][0] - X[0][0]) * (X[1][1] - X[0][1]);
  for (int a = 0; a < 3; ++a) {
    int i = (a + 1) % 3, j = (a + 2) % 3;
    b[a][0] = (X[i][1] - X[j][1]) / a2;
    b[a][1] = (X[j][0] - X[i][0]) / a2;
  }
  *area = 0.5 * a2;
}

int main(void)
{
  const double X[3][2] = {{0.0013, -0.0004}, {0.0051, 0.0007}, {0.0019, 0.0042}};
  double b[3][2], A;
  grads(X, b, &A);
  const double E = 510e6, nu = 0.38, h = 1.5e-4, k = E / (1 - nu * nu), w = A * h * k;
  r2i2_mem_law law = {nu, 0};
  /* rigid rotation (large angles about a skew axis) plus translation */
  double ax[3] = {0.3, -0.5, 0.81}, an = sqrt(0.3 * 0.3 + 0.25 + 0.81 * 0.81), th = 1.9;
  for (int d = 0; d < 3; ++d)
    ax[d] /= an;
  double c = cos(th), s = sin(th), R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R[i][j] = (i == j ? c : 0) + (1 - c) * ax[i] * ax[j];
  R[0][1] -= s * ax[2]; R[0][2] += s * ax[1]; R[1][0] += s * ax[2];
  R[1][2] -= s * ax[0]; R[2][0] -= s * ax[1]; R[2][1] += s * ax[0];
  double x[3][3], f[3][3] = {{0}};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 3; ++i)
      x[a][i] = R[i][0] * X[a][0] + R[i][1] * X[a][1] + 0.0123 * (i + 1);
  double u = r2i2_mem_triangle(&law, x, b, w, k, f, NULL, NULL, NULL);
  double fm = 0;
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      fm = fmax(fm, fabs(f[a][d]));
  /* force scale of a 0.1 % strain: w |b| 1e-3 */
  double fscale = w * fabs(b[0][0]) * 1e-3;
  CHECK(fm < 1e-9 * fscale);
  CHECK(fabs(u) < 1e-9 * w * 1e-6);

  /* patch test: x = F0 X on an unstructured patch, then every element carries the
   * analytic stress and every interior node is in equilibrium */
  test_mesh pm = test_disc(0.01, 4);
  for (int i = 0; i < pm.nnodes; ++i)
    if (!pm.boundary[i]) {
      pm.xy[2 * i] += 3.1e-4 * sin(7.3 * i);
      pm.xy[2 * i + 1] += 2.7e-4 * cos(5.1 * i);
    }
  const double F0[3][2] = {{1.0021, 0.0007}, {-0.0004, 0.9987}, {0.0013, 0.0009}};
  double C11 = 0, C22 = 0, C12 = 0;
  for (int d = 0; d < 3; ++d) {
    C11 += F0[d][0] * F0[d][0];
    C22 += F0[d][1] * F0[d][1];
    C12 += F0[d][0] * F0[d][1];
  }
  double e11 = 0.5 * (C11 - 1), e22 = 0.5 * (C22 - 1), e12 = 0.5 * C12;
  double S11 = k * (e11 + nu * e22), S22 = k * (e22 + nu * e11), S12 = k * (1 - nu) * e12;
  double *fn = calloc((size_t)pm.nnodes * 3, sizeof(double));
  double serr = 0;
  for (int t = 0; t < pm.ntri; ++t) {
    double Xt[3][2], bt[3][2], At, xt[3][3], ft[3][3] = {{0}}, sig[3];
    for (int a = 0; a < 3; ++a) {
      int n = pm.tri[3 * t + a];
      Xt[a][0] = pm.xy[2 * n];
      Xt[a][1] = pm.xy[2 * n + 1];
      for (int d = 0; d < 3; ++d)
        xt[a][d] = F0[d][0] * Xt[a][0] + F0[d][1] * Xt[a][1];
    }
    grads(Xt, bt, &At);
    r2i2_mem_triangle(&law, xt, bt, At * h * k, k, ft, NULL, NULL, sig);
    serr = fmax(serr, fmax(fabs(sig[0] - S11), fmax(fabs(sig[1] - S22), fabs(sig[2] - S12))));
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 3; ++d)
        fn[3 * pm.tri[3 * t + a] + d] += ft[a][d];
  }
  CHECK(serr < 1e-9 * fabs(S11));
  double fin = 0, fedge = 0;
  for (int i = 0; i < pm.nnodes; ++i)
    for (int d = 0; d < 3; ++d)
      (pm.boundary[i] ? (fedge = fmax(fedge, fabs(fn[3 * i + d]))) : (fin = fmax(fin, fabs(fn[3 * i + d]))));
  CHECK(fedge > 0);
  CHECK(fin < 1e-9 * fedge);
  free(fn);
  test_mesh_free(&pm);

  /* membrane, tension-field and hinge forces are minus the gradients of their energies
   * (strain energy, strain energy, theta^2/2) */
  double y[4][3] = {{0.0013, -0.0004, 0.0002}, {0.0052, 0.0008, -0.0003}, {0.0018, 0.0043, 0.0006},
                    {0.0046, 0.0049, 0.0011}};
  for (int mode = 0; mode < 3; ++mode) {
    r2i2_mem_law lw = {nu, mode == 1};
    double g[4][3], fa[4][3] = {{0}};
    int nn = mode == 2 ? 4 : 3;
    double xx[4][3];
    memcpy(xx, y, sizeof xx);
    if (mode == 1) { /* uniaxial stretch with lateral compression: wrinkled */
      for (int a = 0; a < 3; ++a) {
        xx[a][0] = 1.004 * X[a][0];
        xx[a][1] = 0.997 * X[a][1];
        xx[a][2] = 0;
      }
    }
    int state = -1;
    if (mode <= 1) {
      r2i2_mem_triangle(&lw, xx, b, w, k, fa, &state, NULL, NULL);
      if (mode == 1)
        CHECK(state == 1);
    } else {
      double th0 = r2i2_mem_hinge_angle(xx, g);
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d)
          fa[a][d] = -th0 * g[a][d];
    }
    double err = 0, ref = 0;
    for (int a = 0; a < nn; ++a)
      for (int d = 0; d < 3; ++d) {
        double eps = 1e-8, ep[2];
        for (int sg = 0; sg < 2; ++sg) {
          double q[4][3], ff[3][3] = {{0}}, gg[4][3];
          memcpy(q, xx, sizeof q);
          q[a][d] += sg ? -eps : eps;
          if (mode <= 1)
            ep[sg] = r2i2_mem_triangle(&lw, q, b, w, k, ff, NULL, NULL, NULL);
          else {
            double t = r2i2_mem_hinge_angle(q, gg);
            ep[sg] = 0.5 * t * t;
          }
        }
        double fd = -(ep[0] - ep[1]) / (2 * eps);
        err = fmax(err, fabs(fd - fa[a][d]));
        ref = fmax(ref, fabs(fa[a][d]));
      }
    fprintf(stderr, "mode %d: |f - f_fd| / |f| = %.3g\n", mode, err / ref);
    CHECK(ref > 0);
    CHECK(err < 1e-5 * ref);
  }
  /* follower pressure on a closed surface (a tetrahedron, outward normals) is p times
   * the gradient of the enclosed volume, and the volume is exact */
  {
    double v4[4][3] = {{0.0011, 0.0002, -0.0003}, {0.0093, 0.0007, 0.0004}, {0.0021, 0.0078, 0.0006},
                       {0.0034, 0.0029, 0.0081}};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    const double p = 15e3;
    double fp[4][3] = {{0}}, vol = 0;
    for (int fc = 0; fc < 4; ++fc) {
      double xf[3][3], ff[3][3] = {{0}};
      for (int a = 0; a < 3; ++a)
        memcpy(xf[a], v4[faces[fc][a]], sizeof xf[a]);
      vol += r2i2_mem_pressure(xf, p, ff);
      for (int a = 0; a < 3; ++a)
        for (int d = 0; d < 3; ++d)
          fp[faces[fc][a]][d] += ff[a][d];
    }
    double u1[3], u2[3], u3[3], cr[3];
    for (int d = 0; d < 3; ++d) {
      u1[d] = v4[1][d] - v4[0][d];
      u2[d] = v4[2][d] - v4[0][d];
      u3[d] = v4[3][d] - v4[0][d];
    }
    r2i2_mem_cross(u1, u2, cr);
    CHECK_REL(vol, r2i2_mem_dot(cr, u3) / 6.0, 1e-12);
    /* dV/dx of node 3 is (u1 x u2)/6 */
    for (int d = 0; d < 3; ++d)
      CHECK_REL(fp[3][d], p * cr[d] / 6.0, 1e-12);
  }
  /* hinge angle: a flat pair is 0; folding by a known angle returns it */
  {
    double q[4][3] = {{0.5, -1, 0}, {0.5, 1, 0}, {0, 0, 0}, {1, 0, 0}}, g[4][3];
    CHECK_ABS(r2i2_mem_hinge_angle(q, g), 0.0, 1e-15);
    double phi = 0.7;
    q[1][1] = cos(phi);
    q[1][2] = sin(phi);
    CHECK_ABS(fabs(r2i2_mem_hinge_angle(q, g)), phi, 1e-12);
  }
  /* the hinge's atan2 against the library's over both branches */
  double aerr = 0;
  for (int i = -400; i <= 400; ++i) {
    double yy = 0.00371 * i, xx = 0.9 + 0.1 * sin(0.37 * i);
    aerr = fmax(aerr, fabs(r2i2_mem_atan2(yy, xx) - atan2(yy, xx)));
    aerr = fmax(aerr, fabs(r2i2_mem_atan2(yy, -xx) - atan2(yy, -xx)));
  }
  CHECK(aerr < 1e-14);
  return check_result("test_membrane_kernels");
}
