#!/usr/bin/python3
"""Read the fields_test.xdmf/.h5 pair written by test_io_fields with meshio's XDMF
TimeSeriesReader and check points, triangles, times and every field value against
the formulas test_fields.c wrote them from (see the comment at the top of that file).

Values are float64 written and read without conversion, so the only difference can be
the order of floating-point operations between C and Python: tolerance 1e-12 relative.

usage: check_xdmf_meshio.py FILE.xdmf"""
import sys

import numpy as np
import meshio


def expected_mesh():
    pts = np.zeros((9, 3))
    for j in range(3):
        for i in range(3):
            pts[3 * j + i] = (0.0125 * i + 0.001 * j, 0.0075 * j + 0.0005 * i * i, 0.0)
    tri = []
    for j in range(2):
        for i in range(2):
            a = 3 * j + i
            tri += [(a, a + 1, a + 4), (a, a + 4, a + 3)]
    return pts, np.array(tri)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "fields_test.xdmf"
    pts_want, tri_want = expected_mesh()
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    with meshio.xdmf.TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
        check(points.shape == (9, 3), f"points shape {points.shape}, want (9, 3)")
        check(np.array_equal(points, pts_want), f"points differ:\n{points}")
        check(len(cells) == 1 and cells[0].type == "triangle", f"cells {cells}")
        check(np.array_equal(cells[0].data, tri_want), f"triangles differ:\n{cells[0].data}")
        check(reader.num_steps == 2, f"{reader.num_steps} steps, want 2")
        x, y = pts_want[:, 0], pts_want[:, 1]
        xc = x[tri_want].mean(axis=1)
        for k in range(reader.num_steps):
            t, pd, cd = reader.read_data(k)
            t_want = 0.25 + 1.5 * k
            check(t == t_want, f"step {k}: time {t}, want {t_want}")
            check(sorted(pd) == ["T", "v"], f"step {k}: point fields {sorted(pd)}")
            check(sorted(cd) == ["q", "region"], f"step {k}: cell fields {sorted(cd)}")
            T_want = 300 + 2.385 * x - 1.25 * y + 10 * t_want
            check(np.allclose(pd["T"], T_want, rtol=1e-12, atol=0), f"step {k}: T {pd['T']}")
            v_want = np.stack([x * t_want + 1, y - t_want, np.zeros(9)], axis=1)
            check(pd["v"].shape == (9, 3), f"step {k}: v shape {pd['v'].shape}")
            check(np.allclose(pd["v"], v_want, rtol=1e-12, atol=0), f"step {k}: v {pd['v']}")
            q = cd["q"][0]
            check(np.allclose(q, 1000 * xc + t_want, rtol=1e-12, atol=0), f"step {k}: q {q}")
            region = cd["region"][0]
            check(region.dtype == np.int32, f"step {k}: region dtype {region.dtype}")
            check(np.array_equal(region, (7 * np.arange(8) + 3 * k) % 5),
                  f"step {k}: region {region}")

    for f in failures:
        print("check_xdmf_meshio: FAILED:", f, file=sys.stderr)
    if failures:
        return 1
    print("check_xdmf_meshio: all checks passed (9 points, 8 triangles, 2 steps, 4 fields)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
