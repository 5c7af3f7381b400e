"""The viewers under Xvfb (CTest Python.Viewer runs this under xvfb-run): screenshots a test can
compare.

1. `python -m ahc_mujoco.viewer` (what `ahc view` runs): 14 s of the default scene flat out,
   then a screenshot. The scene is framed (the yellow payload and the orange A-frame are in the
   picture) and the three figures carry their lines: crane-tip heave (red) and payload heave
   (blue), the rod (orange) between its bounds, the tension (violet). It is compared with the
   committed reference renders/viewer_t14.png: mean absolute difference under 4 % of full scale.
2. The keys, pressed by script (--press): C at 5 s switches compensation off, so the payload
   follows the crane tip (its line spreads as the red one does; on, it is flatter); K restarts
   with the next controller kind, twice (vs -> vs_published -> backstepping).
3. The stock route, `python -m mujoco.viewer --mjcf models/ahc_scene.xml` (the plugins load
   through the mujoco.plugins entry point): after a few seconds the window shows the payload and
   the A-frame.
"""
import os
import subprocess
import sys
import tempfile
import time

import matplotlib.image as mpimg
import numpy as np

from ahc_mujoco.viewer import grab

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
scene = os.path.join(root, "models", "ahc_scene.xml")
reference = os.path.join(root, "renders", "viewer_t14.png")
python = sys.executable
tmp = tempfile.mkdtemp(prefix="ahc_viewer_")
assert os.environ.get("DISPLAY"), "run under xvfb-run (CTest does)"


def shot(name, *args):
    path = os.path.join(tmp, name)
    r = subprocess.run([python, "-m", "ahc_mujoco.viewer", scene, "--screenshot", path] +
                       list(args), check=True, timeout=300, capture_output=True, text=True)
    print(r.stdout, end="")
    # The window: the top-left 1280x720 of the 1920x1080 screen (the rest is the bare root).
    return mpimg.imread(path)[:720, :1280, :3], r.stdout


def count(img, lo, hi):
    return int(np.sum(np.all((img >= lo) & (img <= hi), axis=-1)))


def colours(img):
    return {
        "payload yellow": count(img, (0.75, 0.6, 0.0), (1.0, 0.9, 0.3)),
        "A-frame orange": count(img, (0.8, 0.35, 0.0), (1.0, 0.6, 0.15)),
        "crane-tip red": count(img, (0.75, 0.2, 0.15), (1.0, 0.45, 0.4)),
        "payload blue": count(img, (0.2, 0.45, 0.85), (0.45, 0.75, 1.0)),
        "tension violet": count(img, (0.6, 0.35, 0.85), (0.85, 0.65, 1.0)),
    }


img, _ = shot("viewer_t14.png", "--duration", "14")
c = colours(img)
print(f"viewer at 14 s, {img.shape[1]}x{img.shape[0]}: {c}")
for name, n in c.items():
    assert n > 150, (name, n)
if os.path.exists(reference):
    ref = mpimg.imread(reference)[..., :3]
    assert ref.shape == img.shape, (ref.shape, img.shape)
    diff = float(np.mean(np.abs(ref - img)))
    print(f"against {reference}: mean absolute difference {100 * diff:.2f} %")
    assert diff < 0.04, diff
else:
    print(f"no reference at {reference}: copy {os.path.join(tmp, 'viewer_t14.png')} there")
    sys.exit(1)

off, log = shot("viewer_off.png", "--duration", "14", "--press", "C@5")
assert "t = 5.00 s: compensation off" in log, log
c_off = colours(off)
print(f"compensation off at 5 s: {c_off}")


def spread(img):
    """The payload line's vertical spread over the heave plot's newest third, as a fraction of
    the crane tip's: the rows of its pixels (the legend, in the plot's top corner, left out)."""
    def rows(lo, hi):
        return np.nonzero(np.all((img >= lo) & (img <= hi), axis=-1)[img.shape[0] * 2 // 3:])
    rb, cb = rows((0.2, 0.45, 0.85), (0.45, 0.75, 1.0))
    rr, cr = rows((0.75, 0.2, 0.15), (1.0, 0.45, 0.4))
    c0 = cr.min() + 2 * (cr.max() - cr.min()) // 3
    top = rr.min() + 0.3 * (rr.max() - rr.min())
    return rb[(cb >= c0) & (rb > top)].std() / rr[(cr >= c0) & (rr > top)].std()


# On, the payload line is flatter than the crane tip's; off, it moves with it.
s_on, s_off = spread(img), spread(off)
print(f"payload line spread / crane tip's, newest third: on {s_on:.2f}, off {s_off:.2f}")
assert s_on < 0.5 and s_off > 0.8, (s_on, s_off)

kind, log = shot("viewer_kind.png", "--duration", "3", "--press", "K@1", "--press", "K@2")
assert "t = 1.00 s: controller kind vs_published (restarts at t = 0)" in log, log
assert "t = 2.00 s: controller kind backstepping (restarts at t = 0)" in log, log

# 3. The stock viewer.
stock = os.path.join(tmp, "stock.png")
proc = subprocess.Popen([python, "-m", "mujoco.viewer", "--mjcf", scene])
try:
    time.sleep(8)
    assert proc.poll() is None, "the stock viewer exited"
    grab(stock)
finally:
    proc.kill()
    proc.wait()
c_stock = colours(mpimg.imread(stock)[:720, :1280, :3])
print(f"stock viewer: {c_stock}")
assert c_stock["payload yellow"] > 150 and c_stock["A-frame orange"] > 150, c_stock
print("ok")
