/* r2i2 membrane — pointwise second derivatives of the energy whose gradient the
 * explicit kernels (kernels.h) compute: the quasi-static solver's Hessian, element by
 * element and hinge by hinge. One energy, two solvers: the explicit force is minus the
 * gradient returned here. Pure functions: no allocation, no I/O; each is checked
 * against finite differences of its own gradient (tests/membrane/test_hessian.c).
 * docs/membrane.md, "Quasi-static solver", has the derivations. */
#ifndef R2I2_PHYSICS_MEMBRANE_HESSIAN_H
#define R2I2_PHYSICS_MEMBRANE_HESSIAN_H

#include <math.h>

#include "physics/membrane/kernels.h"

/* The plane-stress law and its tangent in the strain (e11, e22, g12 = 2 e12): S gets
 * (S11, S22, S12) / k and C = dS/d(e11, e22, g12) (both divided by k = E/(1-nu^2)).
 * St Venant-Kirchhoff: C = [1 nu 0; nu 1 0; 0 0 (1-nu)/2]. The tension field (relaxed
 * energy) in its wrinkled state is S = (1-nu^2) e1 n n with e1 = em + er the largest
 * principal strain, n its direction (cos 2phi = ed/er, sin 2phi = e12/er), so
 * dS = (1-nu^2)/2 [de1 (1 + c2, 1 - c2, s2) + e1 (dc2, -dc2, ds2)]; slack: S = C = 0.
 * Returns the wrinkle state as r2i2_mem_stress. */
static inline int r2i2_mem_stress_tangent(const r2i2_mem_law *law, double e11, double e22, double e12, double S[3],
                                          double C[3][3])
{
  const double nu = law->nu;
  int st = r2i2_mem_stress(law, e11, e22, e12, &S[0], &S[1], &S[2]);
  if (st == 0) {
    C[0][0] = 1.0, C[0][1] = nu, C[0][2] = 0.0;
    C[1][0] = nu, C[1][1] = 1.0, C[1][2] = 0.0;
    C[2][0] = 0.0, C[2][1] = 0.0, C[2][2] = 0.5 * (1.0 - nu);
    return 0;
  }
  for (int i = 0; i < 3; ++i)
    C[i][0] = C[i][1] = C[i][2] = 0.0;
  if (st == 2)
    return 2;
  double ed = 0.5 * (e11 - e22), er = sqrt(ed * ed + e12 * e12);
  double e1 = 0.5 * (e11 + e22) + er, c2 = ed / er, s2 = e12 / er, a = 0.5 * (1.0 - nu * nu);
  /* derivatives along (e11, e22, g12) of em, ed, e12, er, e1, c2, s2 */
  const double dem[3] = {0.5, 0.5, 0.0}, ded[3] = {0.5, -0.5, 0.0}, de12[3] = {0.0, 0.0, 0.5};
  for (int j = 0; j < 3; ++j) {
    double der = (ed * ded[j] + e12 * de12[j]) / er;
    double de1 = dem[j] + der;
    double dc2 = (ded[j] - c2 * der) / er, ds2 = (de12[j] - s2 * der) / er;
    C[0][j] = a * (de1 * (1.0 + c2) + e1 * dc2);
    C[1][j] = a * (de1 * (1.0 - c2) - e1 * dc2);
    C[2][j] = a * (de1 * s2 + e1 * ds2);
  }
  return 1;
}

/* Membrane triangle (the energy of r2i2_mem_triangle): W = w/2 (S11 e11 + S22 e22 +
 * S12 g12). With g1, g2 the deformed tangents and B_a the strain's derivative at node a
 * (rows b_a1 g1, b_a2 g2, b_a2 g1 + b_a1 g2), grad_a = w B_a^T S and
 * H_ab = w (B_a^T C B_b + (b_a . S b_b) I): material plus geometric stiffness.
 * grad[3][3] and H[9][9] (node-major, 3 components each) are overwritten; returns W. */
static inline double r2i2_mem_triangle_hessian(const r2i2_mem_law *law, const double x[3][3], const double b[3][2],
                                               double w, double grad[3][3], double H[9][9])
{
  double g1[3], g2[3];
  for (int d = 0; d < 3; ++d) {
    g1[d] = x[0][d] * b[0][0] + x[1][d] * b[1][0] + x[2][d] * b[2][0];
    g2[d] = x[0][d] * b[0][1] + x[1][d] * b[1][1] + x[2][d] * b[2][1];
  }
  double e11 = 0.5 * (r2i2_mem_dot(g1, g1) - 1.0), e22 = 0.5 * (r2i2_mem_dot(g2, g2) - 1.0);
  double e12 = 0.5 * r2i2_mem_dot(g1, g2);
  double S[3], C[3][3];
  r2i2_mem_stress_tangent(law, e11, e22, e12, S, C);
  double B[3][3][3]; /* B[a][strain][coordinate] */
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) {
      B[a][0][d] = b[a][0] * g1[d];
      B[a][1][d] = b[a][1] * g2[d];
      B[a][2][d] = b[a][1] * g1[d] + b[a][0] * g2[d];
    }
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      grad[a][d] = w * (B[a][0][d] * S[0] + B[a][1][d] * S[1] + B[a][2][d] * S[2]);
  double CB[3][3][3]; /* C B_b: CB[b][strain][coordinate] */
  for (int bb = 0; bb < 3; ++bb)
    for (int i = 0; i < 3; ++i)
      for (int e = 0; e < 3; ++e)
        CB[bb][i][e] = C[i][0] * B[bb][0][e] + C[i][1] * B[bb][1][e] + C[i][2] * B[bb][2][e];
  for (int a = 0; a < 3; ++a)
    for (int bb = 0; bb < 3; ++bb) {
      double geo = S[0] * b[a][0] * b[bb][0] + S[1] * b[a][1] * b[bb][1] +
                   S[2] * (b[a][0] * b[bb][1] + b[a][1] * b[bb][0]);
      for (int d = 0; d < 3; ++d)
        for (int e = 0; e < 3; ++e) {
          double mat = B[a][0][d] * CB[bb][0][e] + B[a][1][d] * CB[bb][1][e] + B[a][2][d] * CB[bb][2][e];
          H[3 * a + d][3 * bb + e] = w * (mat + (d == e ? geo : 0.0));
        }
    }
  return 0.5 * w * (S[0] * e11 + S[1] * e22 + 2.0 * S[2] * e12);
}

/* The pressure work -p V of one face, V = x0 . (x1 x x2) / 6 (the chamber's volume is
 * the sum over its closed surface): grad_0 = -p (x1 x x2)/6 and cyclically, and the
 * Hessian's off-diagonal blocks d2V/dx_a dx_b = -[x_c]_x / 6 for (a, b, c) a cyclic
 * order of (0, 1, 2), their transposes the other way round; no diagonal blocks. So the
 * face's Hessian is symmetric. grad and H are overwritten; returns V. */
static inline double r2i2_mem_pressure_hessian(const double x[3][3], double p, double grad[3][3], double H[9][9])
{
  double c[3][3];
  r2i2_mem_cross(x[1], x[2], c[0]);
  r2i2_mem_cross(x[2], x[0], c[1]);
  r2i2_mem_cross(x[0], x[1], c[2]);
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      grad[a][d] = -p * c[a][d] / 6.0;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      H[i][j] = 0.0;
  const double q = -p / 6.0;
  for (int a = 0; a < 3; ++a) {
    int bb = (a + 1) % 3, cc = (a + 2) % 3;
    const double *v = x[cc];
    /* -[v]_x: the matrix of u -> -(v x u) = u x v */
    double M[3][3] = {{0.0, v[2], -v[1]}, {-v[2], 0.0, v[0]}, {v[1], -v[0], 0.0}};
    for (int d = 0; d < 3; ++d)
      for (int e = 0; e < 3; ++e) {
        H[3 * a + d][3 * bb + e] = q * M[d][e];
        H[3 * bb + e][3 * a + d] = q * M[d][e];
      }
  }
  return r2i2_mem_dot(x[0], c[0]) / 6.0;
}

/* [v]_x, the matrix of u -> v x u */
static inline void r2i2_mem_skew(const double v[3], double M[3][3])
{
  M[0][0] = 0.0, M[0][1] = -v[2], M[0][2] = v[1];
  M[1][0] = v[2], M[1][1] = 0.0, M[1][2] = -v[0];
  M[2][0] = -v[1], M[2][1] = v[0], M[2][2] = 0.0;
}

/* dN/dx_b for N = n/|n|^2 with dn = sum_b J_b dx_b: (I - 2 n n^T/|n|^2) J_b / |n|^2 */
static inline void r2i2_mem_unit_area_jacobian(const double n[3], double q, const double J[3][3], double out[3][3])
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k)
        s += ((i == k ? 1.0 : 0.0) - 2.0 * n[i] * n[k] / q) * J[k][j];
      out[i][j] = s / q;
    }
}

/* Gradient of s = v . e/|e| at the hinge's nodes, v = x_w - x_o (w a wing, o an end of
 * the edge x2 -> x3): ds = dv . t + v . P de / le with t = e/le, P = I - t t^T. */
static inline void r2i2_mem_edge_projection_gradient(const double v[3], const double t[3], double le, int w, int o,
                                                     double g[4][3])
{
  double pv[3], vt = r2i2_mem_dot(v, t);
  for (int d = 0; d < 3; ++d)
    pv[d] = (v[d] - vt * t[d]) / le;
  for (int a = 0; a < 4; ++a)
    g[a][0] = g[a][1] = g[a][2] = 0.0;
  for (int d = 0; d < 3; ++d) {
    g[w][d] += t[d];
    g[o][d] -= t[d];
    g[2][d] -= pv[d];
    g[3][d] += pv[d];
  }
}

/* Discrete hinge energy U = k theta^2 / 2 (the hinge of r2i2_mem_hinge_angle): grad =
 * k theta dtheta and H = k (dtheta dtheta^T + theta d2theta). With N_i = n_i/|n_i|^2,
 * the angle's gradient is g0 = -le N1, g1 = -le N2, g2 = -(s1 N1 + s2 N2),
 * g3 = t1 N1 + t2 N2 (t1 = a1.e/le, s1 = b1.e/le, t2 = b2.e/le, s2 = a2.e/le), and
 * d2theta is its exact derivative: the products' rules with dN_i (unit_area_jacobian
 * of dn1 = ([a1]-[b1]) dx0 + [b1] dx2 - [a1] dx3, dn2 = ([a2]-[b2]) dx1 + [b2] dx3 -
 * [a2] dx2, [v] = [v]_x) and the gradients of le, t_i, s_i. grad[4][3] and H[12][12]
 * are overwritten; returns U, or NAN for a degenerate wing (grad and H zero). */
static inline double r2i2_mem_hinge_hessian(const double x[4][3], double k, double grad[4][3], double H[12][12])
{
  double g[4][3];
  double theta = r2i2_mem_hinge_angle(x, g);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      H[i][j] = 0.0;
  if (!isfinite(theta)) {
    for (int a = 0; a < 4; ++a)
      grad[a][0] = grad[a][1] = grad[a][2] = 0.0;
    return NAN;
  }
  double e[3], a1[3], b1[3], a2[3], b2[3], n1[3], n2[3];
  for (int d = 0; d < 3; ++d) {
    e[d] = x[3][d] - x[2][d];
    a1[d] = x[0][d] - x[2][d];
    b1[d] = x[0][d] - x[3][d];
    a2[d] = x[1][d] - x[3][d];
    b2[d] = x[1][d] - x[2][d];
  }
  r2i2_mem_cross(a1, b1, n1);
  r2i2_mem_cross(a2, b2, n2);
  double le = sqrt(r2i2_mem_dot(e, e)), t[3] = {e[0] / le, e[1] / le, e[2] / le};
  double q1 = r2i2_mem_dot(n1, n1), q2 = r2i2_mem_dot(n2, n2);
  double N1[3] = {n1[0] / q1, n1[1] / q1, n1[2] / q1}, N2[3] = {n2[0] / q2, n2[1] / q2, n2[2] / q2};
  double t1 = r2i2_mem_dot(a1, t), s1 = r2i2_mem_dot(b1, t), t2 = r2i2_mem_dot(b2, t), s2 = r2i2_mem_dot(a2, t);
  /* dN1/dx_b and dN2/dx_b */
  double JN1[4][3][3] = {{{0}}}, JN2[4][3][3] = {{{0}}}, A[3][3], Bm[3][3], J[3][3];
  r2i2_mem_skew(a1, A);
  r2i2_mem_skew(b1, Bm);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      J[i][j] = A[i][j] - Bm[i][j];
  r2i2_mem_unit_area_jacobian(n1, q1, J, JN1[0]);
  r2i2_mem_unit_area_jacobian(n1, q1, Bm, JN1[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      J[i][j] = -A[i][j];
  r2i2_mem_unit_area_jacobian(n1, q1, J, JN1[3]);
  r2i2_mem_skew(a2, A);
  r2i2_mem_skew(b2, Bm);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      J[i][j] = A[i][j] - Bm[i][j];
  r2i2_mem_unit_area_jacobian(n2, q2, J, JN2[1]);
  r2i2_mem_unit_area_jacobian(n2, q2, Bm, JN2[3]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      J[i][j] = -A[i][j];
  r2i2_mem_unit_area_jacobian(n2, q2, J, JN2[2]);
  /* gradients of le, t1, s1, t2, s2 */
  double gle[4][3] = {{0}}, gt1[4][3], gs1[4][3], gt2[4][3], gs2[4][3];
  for (int d = 0; d < 3; ++d) {
    gle[2][d] = -t[d];
    gle[3][d] = t[d];
  }
  r2i2_mem_edge_projection_gradient(a1, t, le, 0, 2, gt1);
  r2i2_mem_edge_projection_gradient(b1, t, le, 0, 3, gs1);
  r2i2_mem_edge_projection_gradient(b2, t, le, 1, 2, gt2);
  r2i2_mem_edge_projection_gradient(a2, t, le, 1, 3, gs2);
  /* d2theta: row block a (g_a), column block b */
  double D[12][12];
  for (int bb = 0; bb < 4; ++bb)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        int c = 3 * bb + j;
        D[0 + i][c] = -(N1[i] * gle[bb][j] + le * JN1[bb][i][j]);
        D[3 + i][c] = -(N2[i] * gle[bb][j] + le * JN2[bb][i][j]);
        D[6 + i][c] = -(N1[i] * gs1[bb][j] + s1 * JN1[bb][i][j] + N2[i] * gs2[bb][j] + s2 * JN2[bb][i][j]);
        D[9 + i][c] = N1[i] * gt1[bb][j] + t1 * JN1[bb][i][j] + N2[i] * gt2[bb][j] + t2 * JN2[bb][i][j];
      }
  const double *gv = &g[0][0];
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) /* the exact d2theta is symmetric; its mean is taken against round-off */
      H[i][j] = k * (gv[i] * gv[j] + theta * 0.5 * (D[i][j] + D[j][i]));
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d < 3; ++d)
      grad[a][d] = k * theta * g[a][d];
  return 0.5 * k * theta * theta;
}

#endif
