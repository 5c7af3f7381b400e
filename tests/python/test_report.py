"""report.html of an `ahc run` (CTest Python.Report): written, self-contained, and not blank in a
real browser.

- a short default-scenario run with frames writes DIR/report.html, which names every figure, the
  metrics, the provenance and inlines the video: no file or network reference;
- headless Chromium (Debian's package) renders it: the screenshot has the figures' colours and
  the page is not mostly white;
- columns.json names each column's role and a coded column's codes (the controller's modes, the
  faults), which the report's labels read;
- --no-report leaves no report, and a rerun into the folder removes the earlier one.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import matplotlib.image as mpimg
import numpy as np

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ahc = os.environ.get("AHC_BIN", os.path.join(root, "build", "bin", "ahc"))
scenario = os.path.join(root, "models", "scenarios", "default.yaml")
out = tempfile.mkdtemp(prefix="ahc_report_")
sets = ["--set", "duration=6", "--set", "settle=2", "--set", "render.fps=5",
        "--set", "render.width=320", "--set", "render.height=180"]
subprocess.run([ahc, "run", scenario, "--out", out] + sets, check=True)
# The coded columns' names come from C++ (columns.json), every one the controller can report:
# a fault run's figure reads "fault: stopping", not "mode 4".
cols = json.load(open(os.path.join(out, "columns.json")))
mode = [c for c in cols if c.get("role") == "ctrl_mode"]
assert mode and mode[0]["levels"]["4"] == "fault: stopping", mode
assert mode[0]["levels"]["6"] == "fault: locked" and mode[0]["levels"]["-2"] == "lower velocity bound"
fault = [c for c in cols if c.get("role") == "fault"]
assert fault and fault[0]["levels"]["1"] == "supply lost", fault
sys.path.insert(0, os.path.join(root, "scripts"))
import report as report_py  # noqa: E402
assert report_py.levels(cols, "ctrl_mode")[5] == "fault: holding"
report = os.path.join(out, "report.html")
page = open(report).read()
print(f"report.html: {len(page) / 1e3:.0f} kB")
for needle in ["Crane tip and payload", "Rod position and velocity", "Controller mode",
               "Rope tension", "heave_reduction", "MuJoCo", "scenario.resolved.yaml",
               "data:video/mp4;base64,", "command line"]:
    assert needle in page, needle
assert page.count("data:image/png;base64,") == 4, page.count("data:image/png;base64,")
# Self-contained: every src is inline.
srcs = re.findall(r"src='([^']{0,30})", page)
assert srcs and all(s.startswith("data:") for s in srcs), srcs

chromium = shutil.which("chromium") or shutil.which("chromium-browser")
assert chromium, "chromium is not installed (scripts/bootstrap installs Debian's package)"
shot = os.path.join(out, "report.png")
subprocess.run([chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                f"--screenshot={shot}", "--window-size=1000,2400", "file://" + report],
               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
img = mpimg.imread(shot)[..., :3]
white = np.all(img > 0.97, axis=-1).mean()
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
# The figures' lines: crane-tip red (C3) and payload blue (C0) pixels.
red = np.sum((img[..., 0] > 0.75) & (img[..., 1] < 0.3) & (img[..., 2] < 0.3))
blue = np.sum((img[..., 2] > 0.6) & (img[..., 0] < 0.25) & (img[..., 1] > 0.35))
print(f"screenshot {img.shape[1]}x{img.shape[0]}: {colours} colours, {100 * white:.0f} % white, "
      f"{red} red and {blue} blue line pixels")
assert colours > 500, colours
assert white < 0.97, white
assert red > 150 and blue > 150, (red, blue)

subprocess.run([ahc, "run", scenario, "--out", out, "--no-report", "--no-render"] + sets,
               check=True)
assert not os.path.exists(report), "a rerun left the earlier report.html"
shutil.rmtree(out)
print("ok")
sys.exit(0)
