"""The inflated shape's figure: `r2i2 run cases/bend-diamond-28x28-converged` on a coarse
mesh (4 / 1.5 mm, the load path on the case mesh: seconds) writes results/shape_inflate.png,
a valid PNG of 1200 x 900 pixels (signature, every chunk's CRC, an 8-bit RGB header, image
data that inflates to the size the header gives, IEND), and run.log names it; the outputs
`curvature` alone also write it, outputs without shape or curvature do not. The figure's
pixels are checked by test_plot_surface."""
import os
import struct
import subprocess
import sys
import zlib

sys.path.insert(0, os.path.join(os.environ["R2I2_SOURCE_DIR"], "tests"))
from r2i2test import R2I2, check, copy_case, finish  # noqa: E402

FAST = ["mesh.size_max=4mm", "mesh.size_min=1.5mm", "solver.membrane.coarse_levels=0"]

tmp, case = copy_case("bend-diamond-28x28-converged")
png = os.path.join(case, "results", "shape_inflate.png")


def run(what, *sets):
    """The case run with the fast mesh and sets; True when it exits 0."""
    r = subprocess.run([R2I2, "-q", "run", case] + [a for kv in FAST + list(sets) for a in ("--set", kv)],
                       capture_output=True, text=True)
    return check(r.returncode == 0, "r2i2 run (%s) exits 0 %s" % (what, r.stderr[-300:]))


def png_problem(path):
    """None for a valid 8-bit RGB PNG of 1200 x 900, else what is wrong with it."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    pos, chunks, idat, header = 8, [], b"", b""
    while pos + 12 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if pos + 12 + n > len(data):
            return "truncated in chunk %s" % kind
        body = data[pos + 8:pos + 8 + n]
        if struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0] != zlib.crc32(kind + body):
            return "bad CRC in chunk %s" % kind
        chunks.append(kind)
        idat += body if kind == b"IDAT" else b""
        header = body if kind == b"IHDR" else header
        pos += 12 + n
    if not chunks or chunks[0] != b"IHDR" or chunks[-1] != b"IEND":
        return "chunks %s" % chunks
    w, h, depth, colour = struct.unpack(">IIBB", header[:10])
    if (w, h, depth, colour) != (1200, 900, 8, 2):
        return "header %d x %d, depth %d, colour type %d" % (w, h, depth, colour)
    if len(zlib.decompress(idat)) != h * (1 + 3 * w):
        return "image data of the wrong size"
    return None


if run("outputs as the case gives them: shape"):
    check(os.path.isfile(png), "results/shape_inflate.png written")
    problem = png_problem(png) if os.path.isfile(png) else "missing"
    check(problem is None, "a valid 1200 x 900 RGB PNG (%s)" % problem)
    log = open(os.path.join(case, "results", "run.log")).read()
    check("the shape in shape_inflate.png" in log, "run.log names the figure")
if run("outputs: curvature", "outputs=[curvature]"):
    check(os.path.isfile(png), "outputs [curvature]: the figure written")
if run("outputs: bend_angle, volume", "outputs=[bend_angle, volume]"):
    check(not os.path.exists(png), "outputs [bend_angle, volume]: no figure")
finish(tmp)
