#!/usr/bin/env python3
"""Alternative bend measures of an inflated actuator from fields.h5 (the last output
step's mid-surface `displacement` and `/mesh/coordinates`, `/mesh/topology`), to test how
much of a bend-angle difference is in the geometry and how much in the measure
(docs/membrane.md, "Mesh convergence with load continuation"). Pure Python + the h5dump/h5ls tools
(no numpy/h5py on the build machines).

    scripts/bend-measures.py RUN_DIR_OR_FIELDS_H5 ...

prints one JSON line per run. Keys (angles in deg, included: 180 when straight):
  centreline_0.06-0.30 (reported)  the summary's membrane.bend_angle.included
                                   (measures.c: principal-axis line of the centreline
                                   nodes |y - yc| <= 0.15 W in x in [0.06, 0.30] L)
  centreline_<c>W                  the same with strip half-width c W
  centreline_<a>-<b>               the same with the band x in [a, b] L
  axis_regression_area             r2i2_mem_bend_axis: area-weighted slope d(mid)/dX over
                                   the whole width of the bands (the additional measure)
  axis_regression_nodes            the same with equal node weights
  axis_regression_area_<a>-<b>     the same over sub-bands (outer and inner halves)
  section_centroid_line            line through the centroids of 12 full-width slabs
                                   0.02 L long (node-averaged)
  section_line_<a>-<b>, _inner, _outer   the same over sub-bands
  arm_plane_axis                   in-plane direction normal to the transverse axis of the
                                   best-fit plane of each whole band
  section_chord_0.08-0.28          chord between slab centroids at 0.06-0.10 and 0.26-0.30 L
  arm_curvature_deg                [left, right]: turning between the outer and inner
                                   half slab-centroid lines of each arm
"""
import math, re, subprocess, sys, json, os

def dset(f, path):
    out = subprocess.run(["h5dump", "-m", "%.17g", "-y", "-w", "0", "-d", path, f], capture_output=True, text=True, check=True).stdout
    body = out[out.index("DATA {") + 6:]
    return [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", body.split("}")[0])]

def steps(f):
    out = subprocess.run(["h5ls", f + "/steps"], capture_output=True, text=True, check=True).stdout
    return sorted(int(l.split()[0]) for l in out.splitlines() if l.strip())

def power(A, x):
    for _ in range(300):
        y = [sum(A[i][j] * x[j] for j in range(3)) for i in range(3)]
        n = math.sqrt(sum(v * v for v in y))
        if not n > 0: break
        x = [v / n for v in y]
    return x

def pca(P):
    n = len(P); c = [sum(p[d] for p in P) / n for d in range(3)]
    A = [[sum((p[a] - c[a]) * (p[b] - c[b]) for p in P) for b in range(3)] for a in range(3)]
    d1 = power(A, [1.0, 0.37, 0.21])
    l1 = sum(d1[a] * A[a][b] * d1[b] for a in range(3) for b in range(3))
    B = [[A[a][b] - l1 * d1[a] * d1[b] for b in range(3)] for a in range(3)]
    d2 = power(B, [0.29, 1.0, 0.13])
    return c, d1, d2

def cross(a, b): return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]
def dot(a, b): return sum(x*y for x, y in zip(a, b))
def norm(a): n = math.sqrt(dot(a, a)); return [v / n for v in a]
def ang(a, b): return math.degrees(math.atan2(math.sqrt(dot(cross(a, b), cross(a, b))), dot(a, b)))
def sub(a, b): return [x - y for x, y in zip(a, b)]

def main(f):
    xy = dset(f, "/mesh/coordinates")
    nn = None
    k = steps(f)[-1]
    disp = dset(f, "/steps/%d/node/displacement" % k)
    nn = len(disp) // 3
    dim = len(xy) // nn
    X = [(xy[dim*i], xy[dim*i+1]) for i in range(nn)]
    mid = [[X[i][0] + disp[3*i], X[i][1] + disp[3*i+1], disp[3*i+2]] for i in range(nn)]
    x0 = min(p[0] for p in X); x1 = max(p[0] for p in X); y0 = min(p[1] for p in X); y1 = max(p[1] for p in X)
    L, W, yc, xm = x1 - x0, y1 - y0, 0.5*(y0+y1), 0.5*(x0+x1)
    def band(side, a, b, cw=None):
        lo, hi = (x0 + a*L, x0 + b*L) if side == 0 else (x1 - b*L, x1 - a*L)
        return [i for i in range(nn) if lo <= X[i][0] <= hi and (cw is None or abs(X[i][1]-yc) <= cw*W)]
    def orient(d, idx):  # point from the middle outward: along the reference |x - xm| increasing
        s = sum(dot(d, mid[i]) * (abs(X[i][0]-xm)) for i in idx) / len(idx) - \
            sum(dot(d, mid[i]) for i in idx) / len(idx) * sum(abs(X[i][0]-xm) for i in idx) / len(idx)
        return d if s > 0 else [-v for v in d]
    def line_fit(a, b, cw=0.15):
        ds = []; rms = []
        for side in (0, 1):
            idx = band(side, a, b, cw); P = [mid[i] for i in idx]
            c, d1, _ = pca(P); d1 = orient(d1, idx); ds.append(d1)
            rms.append(math.sqrt(sum(dot(cross(sub(p, c), d1), cross(sub(p, c), d1)) for p in P) / len(P)))
        return ang(ds[0], ds[1]), ds, rms
    res = {}
    res["centreline_0.06-0.30 (reported)"] = line_fit(0.06, 0.30)[0]
    for cw in (0.05, 0.10, 0.20):
        res["centreline_%.2fW" % cw] = line_fit(0.06, 0.30, cw)[0]
    for a, b in [(0.10, 0.30), (0.06, 0.26), (0.12, 0.30)]:
        res["centreline_%.2f-%.2f" % (a, b)] = line_fit(a, b)[0]
    # section-centroid chord: centroid of full-width slabs at 0.06 L and 0.30 L
    chords = []; axes = []; planes = []; ain = []; aout = []; a2 = []; a3 = []
    for side in (0, 1):
        def cen(a, b):
            idx = band(side, a, b); return [sum(mid[i][d] for i in idx) / len(idx) for d in range(3)]
        outer, inner = cen(0.06, 0.10), cen(0.26, 0.30)
        chords.append(norm(sub(outer, inner)))
        # centroid polyline: full-width slabs 0.02 L thick, PCA line through the slab centroids
        def cline(a, b):
            m = int(round((b - a) / 0.02))
            cs = [cen(a + j*0.02, a + (j+1)*0.02) for j in range(m)]
            c, d1, _ = pca(cs)
            return d1 if dot(d1, sub(cs[0], cs[-1])) > 0 else [-v for v in d1]
        axes.append(cline(0.06, 0.30)); ain.append(cline(0.18, 0.30)); aout.append(cline(0.06, 0.18))
        a2.append(cline(0.10, 0.30)); a3.append(cline(0.06, 0.22))
        # arm plane: full-width band, normal = smallest axis; axis = normal x transverse
        idx = band(side, 0.06, 0.30); P = [mid[i] for i in idx]
        c, e1, e2 = pca(P); n = norm(cross(e1, e2))
        t = e1 if abs(e1[1]) > abs(e2[1]) else e2
        a = norm(cross(t, n)); a = a if dot(a, chords[-1]) > 0 else [-v for v in a]
        planes.append(a)
    # regression of the mid-surface position on the reference x over each arm band,
    # lumped-area weights (a third of each adjacent triangle's reference area)
    top = [int(v) for v in dset(f, "/mesh/topology")]
    w = [0.0] * nn
    for t in range(len(top) // 3):
        a, b, c = top[3*t:3*t+3]
        A = 0.5 * abs((X[b][0]-X[a][0])*(X[c][1]-X[a][1]) - (X[c][0]-X[a][0])*(X[b][1]-X[a][1]))
        for v in (a, b, c): w[v] += A / 3
    def regr(side, a, b, weights):
        idx = band(side, a, b)
        sw = sum(weights[i] for i in idx)
        xb = sum(weights[i] * X[i][0] for i in idx) / sw
        mb = [sum(weights[i] * mid[i][d] for i in idx) / sw for d in range(3)]
        g = [sum(weights[i] * (X[i][0] - xb) * (mid[i][d] - mb[d]) for i in idx) for d in range(3)]
        g = norm(g)
        return g if side == 1 else [-v for v in g]
    for nm, ww in (("axis_regression_area", w), ("axis_regression_nodes", [1.0] * nn)):
        res[nm] = ang(regr(0, 0.06, 0.30, ww), regr(1, 0.06, 0.30, ww))
    res["axis_regression_area_0.06-0.18"] = ang(regr(0, 0.06, 0.18, w), regr(1, 0.06, 0.18, w))
    res["axis_regression_area_0.18-0.30"] = ang(regr(0, 0.18, 0.30, w), regr(1, 0.18, 0.30, w))
    res["section_chord_0.08-0.28"] = ang(chords[0], chords[1])
    res["section_centroid_line"] = ang(axes[0], axes[1])
    res["arm_plane_axis"] = ang(planes[0], planes[1])
    res["section_line_0.10-0.30"] = ang(a2[0], a2[1])
    res["section_line_0.06-0.22"] = ang(a3[0], a3[1])
    res["section_line_inner_0.18-0.30"] = ang(ain[0], ain[1])
    res["section_line_outer_0.06-0.18"] = ang(aout[0], aout[1])
    res["arm_curvature_deg"] = [ang(ain[s], aout[s]) for s in (0, 1)]
    return res

if __name__ == "__main__":
    for d in sys.argv[1:]:
        f = d if d.endswith(".h5") else os.path.join(d, "results", "fields.h5")
        if not os.path.exists(f):
            sys.exit("bend-measures: %s: no such file (expected a run folder with results/fields.h5, or a .h5 file)" % f)
        r = main(f)
        print(os.path.basename(d.rstrip("/")), json.dumps(r))
