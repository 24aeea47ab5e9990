/* r2i2 membrane — pointwise kernels: one linear membrane triangle (Green-Lagrange strain,
 * St Venant-Kirchhoff plane stress, optional tension field), its follower pressure load,
 * and one discrete hinge. Pure functions of their inputs: no allocation, no I/O.
 * docs/membrane.md derives every formula. */
#ifndef R2I2_PHYSICS_MEMBRANE_KERNELS_H
#define R2I2_PHYSICS_MEMBRANE_KERNELS_H

#include <math.h>
#include <stdint.h>
#include <string.h>

typedef struct {
  double nu;            /* Poisson's ratio */
  int tension_field;    /* 1: compression-free stress (mixed wrinkling criterion) */
} r2i2_mem_law;

/* Second Piola-Kirchhoff stress divided by k = E/(1-nu^2), from the Green-Lagrange
 * strain (e11, e22, e12 tensor shear). Returns the wrinkle state: 0 taut, 1 wrinkled
 * (uniaxial tension field), 2 slack. */
static inline int r2i2_mem_stress(const r2i2_mem_law *law, double e11, double e22, double e12,
                                  double *s11, double *s22, double *s12)
{
  const double nu = law->nu;
  *s11 = e11 + nu * e22;
  *s22 = e22 + nu * e11;
  *s12 = (1.0 - nu) * e12;
  if (!law->tension_field)
    return 0;
  /* smallest principal stress; taut when it is not compressive */
  double sm = 0.5 * (*s11 + *s22), sd = 0.5 * (*s11 - *s22);
  double sr = sqrt(sd * sd + *s12 * *s12);
  if (sm - sr >= 0.0)
    return 0;
  /* largest principal strain and its direction */
  double em = 0.5 * (e11 + e22), ed = 0.5 * (e11 - e22);
  double er = sqrt(ed * ed + e12 * e12);
  double e1 = em + er;
  if (e1 <= 0.0) {
    *s11 = *s22 = *s12 = 0.0;
    return 2;
  }
  /* uniaxial tension (1 - nu^2) E e1 along the direction n of e1: S = (1-nu^2) e1 n n */
  double c2 = er > 0 ? ed / er : 1.0, s2 = er > 0 ? e12 / er : 0.0; /* cos 2phi, sin 2phi */
  double a = (1.0 - nu * nu) * e1;
  *s11 = a * 0.5 * (1.0 + c2);
  *s22 = a * 0.5 * (1.0 - c2);
  *s12 = a * 0.5 * s2;
  return 1;
}

/* Membrane triangle: positions x[3][3], reference shape-function gradients b[3][2]
 * (dN_a/dX), w = A0 h E/(1-nu^2). Adds the internal force (minus the energy gradient)
 * to f[3][3]; returns the strain energy. strain/stress_out (may be NULL) get
 * (e11, e22, e12) and (S11, S22, S12) in Pa. */
static inline double r2i2_mem_triangle(const r2i2_mem_law *law, const double x[3][3], const double b[3][2],
                                       double w, double k, double f[3][3], int *state, double *strain_out,
                                       double *stress_out)
{
  double g1[3], g2[3];
  for (int d = 0; d < 3; ++d) {
    g1[d] = x[0][d] * b[0][0] + x[1][d] * b[1][0] + x[2][d] * b[2][0];
    g2[d] = x[0][d] * b[0][1] + x[1][d] * b[1][1] + x[2][d] * b[2][1];
  }
  double e11 = 0.5 * (g1[0] * g1[0] + g1[1] * g1[1] + g1[2] * g1[2] - 1.0);
  double e22 = 0.5 * (g2[0] * g2[0] + g2[1] * g2[1] + g2[2] * g2[2] - 1.0);
  double e12 = 0.5 * (g1[0] * g2[0] + g1[1] * g2[1] + g1[2] * g2[2]);
  double s11, s22, s12;
  int st = r2i2_mem_stress(law, e11, e22, e12, &s11, &s22, &s12);
  if (state)
    *state = st;
  if (strain_out) {
    strain_out[0] = e11;
    strain_out[1] = e22;
    strain_out[2] = e12;
  }
  if (stress_out) {
    stress_out[0] = k * s11;
    stress_out[1] = k * s22;
    stress_out[2] = k * s12;
  }
  for (int a = 0; a < 3; ++a) {
    double p1 = s11 * b[a][0] + s12 * b[a][1];
    double p2 = s12 * b[a][0] + s22 * b[a][1];
    for (int d = 0; d < 3; ++d)
      f[a][d] -= w * (g1[d] * p1 + g2[d] * p2);
  }
  return 0.5 * w * (s11 * e11 + s22 * e22 + 2.0 * s12 * e12);
}

/* Follower pressure on a triangle: f_a += p/3 A n = p/6 (x1-x0) x (x2-x0) for each node.
 * Returns the triangle's contribution x0 . (x1 x x2) / 6 to the enclosed volume. */
static inline double r2i2_mem_pressure(const double x[3][3], double p, double f[3][3])
{
  double u[3] = {x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
  double v[3] = {x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]};
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  double c = p / 6.0;
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      f[a][d] += c * n[d];
  double c12[3] = {x[1][1] * x[2][2] - x[1][2] * x[2][1], x[1][2] * x[2][0] - x[1][0] * x[2][2],
                   x[1][0] * x[2][1] - x[1][1] * x[2][0]};
  return (x[0][0] * c12[0] + x[0][1] * c12[1] + x[0][2] * c12[2]) / 6.0;
}

static inline void r2i2_mem_cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double r2i2_mem_dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* atan2(y, x), with a polynomial for the common case of a nearly flat hinge (x > 0,
 * |y| <= 0.25 x) and the library otherwise. */
/* atan(t) = t (1 - t^2 s(t^2)) for |t| <= 1/4, s a degree-6 polynomial in t^2 fitted to
 * the minimax relative error of atan (scripts/atan-fit.py: 1.0e-15 at most over [0, 1/4],
 * against 4.2e-14 for the Taylor series to t^19, which takes 8 steps and a division):
 * shared by the scalar and the lane kernels so that both do the
 * same operations. */
/* Estrin's scheme: the pairs and the powers are independent, so the chain from t2 to s is 3
 * multiply-adds deep instead of Horner's 6 (the hinge kernel is latency-bound on it:
 * docs/performance.md, "The explicit solver's force pass"). A macro, so that the scalar and the vector kernels do
 * the same operations: t2, its square u2 and u4 = u2^2, doubles or vectors of doubles. */
#define R2I2_MEM_ATAN_SERIES(t2, u2, u4)                                                                  \
  ((0.33333333333263604 + -0.19999999974345312 * (t2)) + (0.1428571096360252 + -0.11110904266733018 * (t2)) * (u2) + \
   ((0.09083934113034758 + -0.07560945237655677 * (t2)) + 0.05347030355923112 * (u2)) * (u4))

static inline double r2i2_mem_atan_series(double t2)
{
  double u2 = t2 * t2, u4 = u2 * u2;
  return R2I2_MEM_ATAN_SERIES(t2, u2, u4);
}

static inline double r2i2_mem_atan2(double y, double x)
{
  if (x > 0 && fabs(y) <= 0.25 * x) {
    double t = y / x, t2 = t * t;
    double s = r2i2_mem_atan_series(t2);
    return t * (1.0 - t2 * s);
  }
  return atan2(y, x);
}

/* Discrete hinge: x[0], x[1] the wings, x[2] -> x[3] the shared edge, with triangles
 * (x0, x2, x3) and (x1, x3, x2) consistently oriented. Returns the dihedral angle theta
 * (0 when flat) and its gradient g[4][3]; returns NAN for a degenerate wing. */
/* The hinge's edge e = x3 - x2, the wings' edge vectors a1 = x0 - x2, b1 = x0 - x3,
 * a2 = x1 - x3, b2 = x1 - x2 and the wings' normals n1 = a1 x b1, n2 = a2 x b2
 * (twice their areas). */
static inline void r2i2_mem_hinge_frame(const double x[4][3], double e[3], double a1[3], double b1[3], double a2[3],
                                        double b2[3], double n1[3], double n2[3])
{
  for (int d = 0; d < 3; ++d) {
    e[d] = x[3][d] - x[2][d];
    a1[d] = x[0][d] - x[2][d];
    b1[d] = x[0][d] - x[3][d];
    a2[d] = x[1][d] - x[3][d];
    b2[d] = x[1][d] - x[2][d];
  }
  r2i2_mem_cross(a1, b1, n1);
  r2i2_mem_cross(a2, b2, n2);
}

static inline double r2i2_mem_hinge_angle(const double x[4][3], double g[4][3])
{
  double e[3], a1[3], b1[3], a2[3], b2[3], n1[3], n2[3];
  r2i2_mem_hinge_frame(x, e, a1, b1, a2, b2, n1, n2);
  double l2 = r2i2_mem_dot(e, e), le = sqrt(l2);
  double q1 = r2i2_mem_dot(n1, n1), q2 = r2i2_mem_dot(n2, n2);
  if (!(q1 > 0) || !(q2 > 0) || !(le > 0)) {
    for (int a = 0; a < 4; ++a)
      g[a][0] = g[a][1] = g[a][2] = 0.0;
    return NAN;
  }
  double m[3], il = 1.0 / le;
  r2i2_mem_cross(n1, n2, m);
  double theta = r2i2_mem_atan2(r2i2_mem_dot(m, e), r2i2_mem_dot(n1, n2) * le);
  double i1 = 1.0 / q1, i2 = 1.0 / q2;
  double t1 = r2i2_mem_dot(a1, e) * il, t2 = r2i2_mem_dot(b2, e) * il;
  double s1 = r2i2_mem_dot(b1, e) * il, s2 = r2i2_mem_dot(a2, e) * il;
  for (int d = 0; d < 3; ++d) {
    g[0][d] = -le * n1[d] * i1;
    g[1][d] = -le * n2[d] * i2;
    g[2][d] = -(s1 * n1[d] * i1 + s2 * n2[d] * i2);
    g[3][d] = t1 * n1[d] * i1 + t2 * n2[d] * i2;
  }
  return theta;
}

/* The hinge of r2i2_mem_hinge_angle for R2I2_MEM_HL hinges at once, lane-wise: x[a][d][l]
 * is coordinate d of node a of hinge l; returns theta[l] and g[a][d][l]. Every lane does
 * exactly the operations of r2i2_mem_hinge_angle, in the same order, so the results are
 * bit-identical to it (test_membrane_kernels); the lanes are independent, so their
 * latency chains (the divisions and the atan2 series) overlap and the loops vectorise.
 * The series runs on every lane; lanes outside its range, or with a degenerate wing,
 * are fixed up one by one afterwards. */
enum { R2I2_MEM_HL = 4 };
/* the lane kernels are inlined into each instruction-set variant of the force pass */
#if defined(__GNUC__) || defined(__clang__)
#define R2I2_MEM_LANES_INLINE static inline __attribute__((always_inline))
#else
#define R2I2_MEM_LANES_INLINE static inline
#endif

/* The lanes the hinge series cannot take, one by one (rare: a hinge bent beyond 14 degrees,
 * or a degenerate wing: theta NAN, no gradient): q1, q2 the squared norms of the two wings'
 * normals, le the hinge length, (xs, ys) the atan2 arguments, as the lane kernels have them. */
R2I2_MEM_LANES_INLINE void r2i2_mem_hinge_fixup(const double *q1, const double *q2, const double *le,
                                                const double *xs, const double *ys, double *theta,
                                                double g[4][3][R2I2_MEM_HL])
{
  for (int l = 0; l < R2I2_MEM_HL; ++l) {
    if (!(q1[l] > 0) || !(q2[l] > 0) || !(le[l] > 0)) {
      theta[l] = NAN;
      for (int a = 0; a < 4; ++a)
        g[a][0][l] = g[a][1][l] = g[a][2][l] = 0.0;
    } else if (!(xs[l] > 0 && fabs(ys[l]) <= 0.25 * xs[l]))
      theta[l] = atan2(ys[l], xs[l]);
  }
}

/* The follower pressure of the lanes that carry it (f += c n per node, c = p/6 and n the
 * unnormalised normal 2 A n); a lane without pressure has no volume share. */
R2I2_MEM_LANES_INLINE void r2i2_mem_pressure_add(const int *pres, const double *c, const double n[3][R2I2_MEM_HL],
                                                 double f[3][3][R2I2_MEM_HL], double *v)
{
  for (int l = 0; l < R2I2_MEM_HL; ++l)
    if (pres[l])
      for (int a = 0; a < 3; ++a)
        for (int d = 0; d < 3; ++d)
          f[a][d][l] += c[l] * n[d][l];
    else
      v[l] = 0.0;
}

#if !defined(R2I2_NO_VECTOR_EXT) && (defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12))
/* With GCC >= 12 or clang the lanes are one vector value each (vector extensions), so
 * the compiler keeps them in registers instead of arrays on the stack; the operations
 * are those of the array version below, in the same order (elementwise IEEE arithmetic:
 * the same bits, test_membrane_lanes). */
/* R2I2_NO_VECTOR_EXT forces the array version (what other compilers build); the test
 * command builds the kernel tests that way too (scripts/setup.sh). */
#define R2I2_MEM_VLANES 1
typedef double r2i2_v4d __attribute__((vector_size(4 * sizeof(double))));
typedef long long r2i2_v4di __attribute__((vector_size(4 * sizeof(long long)))); /* comparisons */
_Static_assert(R2I2_MEM_HL == 4, "the vector lanes are 4 doubles");
/* (macros, not functions: a vector value passed or returned would change the ABI) */
#define R2I2_V4D_LOAD(v, p) memcpy(&(v), (p), sizeof(v))
#define R2I2_V4D_STORE(p, v) memcpy((p), &(v), sizeof(v))

#endif

R2I2_MEM_LANES_INLINE void r2i2_mem_hinge_angle_lanes(const double x[4][3][R2I2_MEM_HL], double theta[R2I2_MEM_HL],
                                                      double g[4][3][R2I2_MEM_HL])
{
  enum { L = R2I2_MEM_HL };
#ifdef R2I2_MEM_VLANES
  typedef r2i2_v4d V;
  V e[3], a1[3], b1[3], a2[3], b2[3], n1[3], n2[3], m[3];
  for (int d = 0; d < 3; ++d) {
    V x0, x1, x2, x3;
    R2I2_V4D_LOAD(x0, x[0][d]);
    R2I2_V4D_LOAD(x1, x[1][d]);
    R2I2_V4D_LOAD(x2, x[2][d]);
    R2I2_V4D_LOAD(x3, x[3][d]);
    e[d] = x3 - x2;
    a1[d] = x0 - x2;
    b1[d] = x0 - x3;
    a2[d] = x1 - x3;
    b2[d] = x1 - x2;
  }
  n1[0] = a1[1] * b1[2] - a1[2] * b1[1];
  n1[1] = a1[2] * b1[0] - a1[0] * b1[2];
  n1[2] = a1[0] * b1[1] - a1[1] * b1[0];
  n2[0] = a2[1] * b2[2] - a2[2] * b2[1];
  n2[1] = a2[2] * b2[0] - a2[0] * b2[2];
  n2[2] = a2[0] * b2[1] - a2[1] * b2[0];
  double l2a[L], lea[L];
  V l2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2], le;
  R2I2_V4D_STORE(l2a, l2);
  for (int l = 0; l < L; ++l)
    lea[l] = sqrt(l2a[l]);
  const V one = {1.0, 1.0, 1.0, 1.0};
  R2I2_V4D_LOAD(le, lea);
  V il = one / le;
  V q1 = n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2];
  V q2 = n2[0] * n2[0] + n2[1] * n2[1] + n2[2] * n2[2];
  m[0] = n1[1] * n2[2] - n1[2] * n2[1];
  m[1] = n1[2] * n2[0] - n1[0] * n2[2];
  m[2] = n1[0] * n2[1] - n1[1] * n2[0];
  /* the atan2 arguments scaled by le (so that t needs le but not il: a shorter chain) */
  V ys = m[0] * e[0] + m[1] * e[1] + m[2] * e[2];
  V xs = (n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]) * le;
  { /* the series of r2i2_mem_atan2 (r2i2_mem_atan_series, lane-wise) */
    V t = ys / xs, t2 = t * t;
    V u2 = t2 * t2, u4 = u2 * u2;
    V s = R2I2_MEM_ATAN_SERIES(t2, u2, u4);
    V th = t * (1.0 - t2 * s);
    R2I2_V4D_STORE(theta, th);
  }
  V i1 = one / q1, i2 = one / q2;
  V t1 = (a1[0] * e[0] + a1[1] * e[1] + a1[2] * e[2]) * il;
  V t2 = (b2[0] * e[0] + b2[1] * e[1] + b2[2] * e[2]) * il;
  V s1 = (b1[0] * e[0] + b1[1] * e[1] + b1[2] * e[2]) * il;
  V s2 = (a2[0] * e[0] + a2[1] * e[1] + a2[2] * e[2]) * il;
  for (int d = 0; d < 3; ++d) {
    V g0 = -le * n1[d] * i1, g1 = -le * n2[d] * i2;
    V g2 = -(s1 * n1[d] * i1 + s2 * n2[d] * i2), g3 = t1 * n1[d] * i1 + t2 * n2[d] * i2;
    R2I2_V4D_STORE(g[0][d], g0);
    R2I2_V4D_STORE(g[1][d], g1);
    R2I2_V4D_STORE(g[2][d], g2);
    R2I2_V4D_STORE(g[3][d], g3);
  }
  /* the lanes that need fixing up (the tests of the loop below, lane-wise: |ys| by
   * clearing the sign bit, as fabs) */
  const r2i2_v4di sign = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
  V ya = (V)((r2i2_v4di)ys & sign);
  r2i2_v4di ok = (q1 > 0.0) & (q2 > 0.0) & (le > 0.0) & (xs > 0.0) & (ya <= 0.25 * xs);
  if (ok[0] & ok[1] & ok[2] & ok[3])
    return;
  double q1a[L], q2a[L], xsa[L], ysa[L];
  R2I2_V4D_STORE(q1a, q1);
  R2I2_V4D_STORE(q2a, q2);
  R2I2_V4D_STORE(xsa, xs);
  R2I2_V4D_STORE(ysa, ys);
  r2i2_mem_hinge_fixup(q1a, q2a, lea, xsa, ysa, theta, g);
#else
  double e[3][L], a1[3][L], b1[3][L], a2[3][L], b2[3][L], n1[3][L], n2[3][L], m[3][L];
  double le[L], il[L], q1[L], q2[L], ys[L], xs[L];
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) {
      e[d][l] = x[3][d][l] - x[2][d][l];
      a1[d][l] = x[0][d][l] - x[2][d][l];
      b1[d][l] = x[0][d][l] - x[3][d][l];
      a2[d][l] = x[1][d][l] - x[3][d][l];
      b2[d][l] = x[1][d][l] - x[2][d][l];
    }
  for (int l = 0; l < L; ++l) {
    n1[0][l] = a1[1][l] * b1[2][l] - a1[2][l] * b1[1][l];
    n1[1][l] = a1[2][l] * b1[0][l] - a1[0][l] * b1[2][l];
    n1[2][l] = a1[0][l] * b1[1][l] - a1[1][l] * b1[0][l];
    n2[0][l] = a2[1][l] * b2[2][l] - a2[2][l] * b2[1][l];
    n2[1][l] = a2[2][l] * b2[0][l] - a2[0][l] * b2[2][l];
    n2[2][l] = a2[0][l] * b2[1][l] - a2[1][l] * b2[0][l];
    double l2 = e[0][l] * e[0][l] + e[1][l] * e[1][l] + e[2][l] * e[2][l];
    le[l] = sqrt(l2);
    il[l] = 1.0 / le[l];
    q1[l] = n1[0][l] * n1[0][l] + n1[1][l] * n1[1][l] + n1[2][l] * n1[2][l];
    q2[l] = n2[0][l] * n2[0][l] + n2[1][l] * n2[1][l] + n2[2][l] * n2[2][l];
    m[0][l] = n1[1][l] * n2[2][l] - n1[2][l] * n2[1][l];
    m[1][l] = n1[2][l] * n2[0][l] - n1[0][l] * n2[2][l];
    m[2][l] = n1[0][l] * n2[1][l] - n1[1][l] * n2[0][l];
    ys[l] = m[0][l] * e[0][l] + m[1][l] * e[1][l] + m[2][l] * e[2][l]; /* both scaled by le */
    xs[l] = (n1[0][l] * n2[0][l] + n1[1][l] * n2[1][l] + n1[2][l] * n2[2][l]) * le[l];
  }
  for (int l = 0; l < L; ++l) { /* the series of r2i2_mem_atan2 */
    double t = ys[l] / xs[l], t2 = t * t;
    double s = r2i2_mem_atan_series(t2);
    theta[l] = t * (1.0 - t2 * s);
  }
  for (int l = 0; l < L; ++l) {
    double i1 = 1.0 / q1[l], i2 = 1.0 / q2[l];
    double t1 = (a1[0][l] * e[0][l] + a1[1][l] * e[1][l] + a1[2][l] * e[2][l]) * il[l];
    double t2 = (b2[0][l] * e[0][l] + b2[1][l] * e[1][l] + b2[2][l] * e[2][l]) * il[l];
    double s1 = (b1[0][l] * e[0][l] + b1[1][l] * e[1][l] + b1[2][l] * e[2][l]) * il[l];
    double s2 = (a2[0][l] * e[0][l] + a2[1][l] * e[1][l] + a2[2][l] * e[2][l]) * il[l];
    for (int d = 0; d < 3; ++d) {
      g[0][d][l] = -le[l] * n1[d][l] * i1;
      g[1][d][l] = -le[l] * n2[d][l] * i2;
      g[2][d][l] = -(s1 * n1[d][l] * i1 + s2 * n2[d][l] * i2);
      g[3][d][l] = t1 * n1[d][l] * i1 + t2 * n2[d][l] * i2;
    }
  }
  /* which lanes need fixing up: one test over the lanes (it vectorises), then the lanes
   * one by one only if some lane does (rare: a hinge bent beyond 14 degrees) */
  int fix = 0;
  for (int l = 0; l < L; ++l)
    fix |= !(q1[l] > 0) | !(q2[l] > 0) | !(le[l] > 0) | !(xs[l] > 0) | !(fabs(ys[l]) <= 0.25 * xs[l]);
  if (!fix)
    return;
  r2i2_mem_hinge_fixup(q1, q2, le, xs, ys, theta, g);
#endif
}

/* r2i2_mem_triangle without the tension field (taut law, strain/stress not returned)
 * plus the follower pressure of r2i2_mem_pressure, for R2I2_MEM_HL triangles at once:
 * x[a][d][l], b[a][k][l], w[l]; c[l] = p/6 of lane l (0 and no pressure where pres[l] is
 * 0). Same operations in the same order as the two scalar kernels, lane by lane, so
 * bit-identical to them: f gets the membrane force, then the pressure force where
 * pres[l]; u[l] the strain energy, v[l] the volume contribution (0 where !pres[l]). */
R2I2_MEM_LANES_INLINE void r2i2_mem_triangle_lanes(double nu, const double x[3][3][R2I2_MEM_HL],
                                                   const double b[3][2][R2I2_MEM_HL], const double w[R2I2_MEM_HL],
                                                   const double c[R2I2_MEM_HL], const int pres[R2I2_MEM_HL],
                                                   double f[3][3][R2I2_MEM_HL], double u[R2I2_MEM_HL],
                                                   double v[R2I2_MEM_HL])
{
  enum { L = R2I2_MEM_HL };
#ifdef R2I2_MEM_VLANES
  typedef r2i2_v4d V;
  V xv[3][3], bv[3][2], g1[3], g2[3];
  for (int a = 0; a < 3; ++a) {
    for (int d = 0; d < 3; ++d)
      R2I2_V4D_LOAD(xv[a][d], x[a][d]);
    R2I2_V4D_LOAD(bv[a][0], b[a][0]);
    R2I2_V4D_LOAD(bv[a][1], b[a][1]);
  }
  for (int d = 0; d < 3; ++d) {
    g1[d] = xv[0][d] * bv[0][0] + xv[1][d] * bv[1][0] + xv[2][d] * bv[2][0];
    g2[d] = xv[0][d] * bv[0][1] + xv[1][d] * bv[1][1] + xv[2][d] * bv[2][1];
  }
  V wv;
  R2I2_V4D_LOAD(wv, w);
  V e11 = 0.5 * (g1[0] * g1[0] + g1[1] * g1[1] + g1[2] * g1[2] - 1.0);
  V e22 = 0.5 * (g2[0] * g2[0] + g2[1] * g2[1] + g2[2] * g2[2] - 1.0);
  V e12 = 0.5 * (g1[0] * g2[0] + g1[1] * g2[1] + g1[2] * g2[2]);
  V s11 = e11 + nu * e22, s22 = e22 + nu * e11, s12 = (1.0 - nu) * e12;
  V uv = 0.5 * wv * (s11 * e11 + s22 * e22 + 2.0 * s12 * e12);
  R2I2_V4D_STORE(u, uv);
  V fv[3][3];
  for (int a = 0; a < 3; ++a) {
    V p1 = s11 * bv[a][0] + s12 * bv[a][1];
    V p2 = s12 * bv[a][0] + s22 * bv[a][1];
    for (int d = 0; d < 3; ++d)
      fv[a][d] = 0.0 - wv * (g1[d] * p1 + g2[d] * p2);
  }
  V uu[3] = {xv[1][0] - xv[0][0], xv[1][1] - xv[0][1], xv[1][2] - xv[0][2]};
  V vv[3] = {xv[2][0] - xv[0][0], xv[2][1] - xv[0][1], xv[2][2] - xv[0][2]};
  V n[3] = {uu[1] * vv[2] - uu[2] * vv[1], uu[2] * vv[0] - uu[0] * vv[2], uu[0] * vv[1] - uu[1] * vv[0]};
  V c0 = xv[1][1] * xv[2][2] - xv[1][2] * xv[2][1];
  V c1 = xv[1][2] * xv[2][0] - xv[1][0] * xv[2][2];
  V c2 = xv[1][0] * xv[2][1] - xv[1][1] * xv[2][0];
  V vol = (xv[0][0] * c0 + xv[0][1] * c1 + xv[0][2] * c2) / 6.0;
  R2I2_V4D_STORE(v, vol);
  if (pres[0] && pres[1] && pres[2] && pres[3]) { /* the common block: every lane under pressure */
    V cv;
    R2I2_V4D_LOAD(cv, c);
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 3; ++d) {
        V fa = fv[a][d] + cv * n[d];
        R2I2_V4D_STORE(f[a][d], fa);
      }
    return;
  }
  double na[3][L];
  for (int a = 0; a < 3; ++a) {
    R2I2_V4D_STORE(na[a], n[a]);
    for (int d = 0; d < 3; ++d)
      R2I2_V4D_STORE(f[a][d], fv[a][d]);
  }
  r2i2_mem_pressure_add(pres, c, (const double(*)[R2I2_MEM_HL])na, f, v);
#else
  double g1[3][L], g2[3][L], s11[L], s22[L], s12[L];
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) {
      g1[d][l] = x[0][d][l] * b[0][0][l] + x[1][d][l] * b[1][0][l] + x[2][d][l] * b[2][0][l];
      g2[d][l] = x[0][d][l] * b[0][1][l] + x[1][d][l] * b[1][1][l] + x[2][d][l] * b[2][1][l];
    }
  for (int l = 0; l < L; ++l) {
    double e11 = 0.5 * (g1[0][l] * g1[0][l] + g1[1][l] * g1[1][l] + g1[2][l] * g1[2][l] - 1.0);
    double e22 = 0.5 * (g2[0][l] * g2[0][l] + g2[1][l] * g2[1][l] + g2[2][l] * g2[2][l] - 1.0);
    double e12 = 0.5 * (g1[0][l] * g2[0][l] + g1[1][l] * g2[1][l] + g1[2][l] * g2[2][l]);
    s11[l] = e11 + nu * e22;
    s22[l] = e22 + nu * e11;
    s12[l] = (1.0 - nu) * e12;
    u[l] = 0.5 * w[l] * (s11[l] * e11 + s22[l] * e22 + 2.0 * s12[l] * e12);
  }
  for (int a = 0; a < 3; ++a)
    for (int l = 0; l < L; ++l) {
      double p1 = s11[l] * b[a][0][l] + s12[l] * b[a][1][l];
      double p2 = s12[l] * b[a][0][l] + s22[l] * b[a][1][l];
      for (int d = 0; d < 3; ++d)
        f[a][d][l] = 0.0 - w[l] * (g1[d][l] * p1 + g2[d][l] * p2);
    }
  double n[3][L];
  for (int l = 0; l < L; ++l) {
    double uu[3] = {x[1][0][l] - x[0][0][l], x[1][1][l] - x[0][1][l], x[1][2][l] - x[0][2][l]};
    double vv[3] = {x[2][0][l] - x[0][0][l], x[2][1][l] - x[0][1][l], x[2][2][l] - x[0][2][l]};
    n[0][l] = uu[1] * vv[2] - uu[2] * vv[1];
    n[1][l] = uu[2] * vv[0] - uu[0] * vv[2];
    n[2][l] = uu[0] * vv[1] - uu[1] * vv[0];
    double c0 = x[1][1][l] * x[2][2][l] - x[1][2][l] * x[2][1][l];
    double c1 = x[1][2][l] * x[2][0][l] - x[1][0][l] * x[2][2][l];
    double c2 = x[1][0][l] * x[2][1][l] - x[1][1][l] * x[2][0][l];
    v[l] = (x[0][0][l] * c0 + x[0][1][l] * c1 + x[0][2][l] * c2) / 6.0;
  }
  r2i2_mem_pressure_add(pres, c, (const double(*)[R2I2_MEM_HL])n, f, v);
#endif
}

#endif
