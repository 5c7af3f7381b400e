"""The viewer and the report find their signals by role, as the C++ side does (no display needed).

The rig scene with every scored sensor renamed and its roles declared in <custom> (as
tests/app_test.cc's renamed scene): the viewer's four lines (crane tip, payload, rod, tension)
over 3 s of stepping equal the original scene's value for value, and a run's report reads the
same payload, rod and tension series from its columns.json. Without the declarations the
viewer's lines would be NaN (it used to find the sensors by fixed names).
"""
import json
import os
import subprocess
import sys
import tempfile

import mujoco
import numpy as np

from ahc_mujoco import ahc_binary
from ahc_mujoco.viewer import Live, role_addresses

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "scripts"))
import report  # noqa: E402

scene = os.path.join(root, "models", "ahc_scene.xml")
tmp = tempfile.mkdtemp(prefix="ahc_roles_")
renames = [
    ('name="crane_tip_z"', 'name="tip_heave"'),
    ('name="payload_z"', 'name="hook_heave"'),
    ('name="piston_pos"', 'name="ram_stroke"'),
    ('name="piston_vel"', 'name="ram_speed"'),
    ('name="cable_tension"', 'name="rope_load"'),
    ('value="cable_tension"', 'value="rope_load"'),
]
xml = open(scene).read()
for old, new in renames:
    assert old in xml, old
    xml = xml.replace(old, new)
roles = ('<custom><text name="ahc.role.crane_tip_z" data="tip_heave"/>'
         '<text name="ahc.role.payload_z" data="hook_heave"/>'
         '<text name="ahc.role.piston_pos" data="ram_stroke"/>'
         '<text name="ahc.role.piston_vel" data="ram_speed"/>'
         '<text name="ahc.role.cable_tension" data="rope_load"/></custom>\n</mujoco>')
i = xml.rindex("</mujoco>")
renamed = os.path.join(os.path.dirname(scene), f".renamed_{os.getpid()}.xml")
try:
    with open(renamed, "w") as f:
        f.write(xml[:i] + roles + xml[i + len("</mujoco>"):])

    # The viewer's lines.
    addresses = role_addresses(renamed)
    print(f"renamed scene's roles: {addresses}")
    histories = []
    for path in (scene, renamed):
        live = Live(path)
        for _ in range(3000):
            mujoco.mj_step(live.m, live.d)
            live.record()
        histories.append(np.array(live.history))
    a, b = histories
    assert a.shape == b.shape and a.shape[1] == 5, (a.shape, b.shape)
    assert np.all(np.isfinite(b)), "a viewer line of the renamed scene is NaN"
    assert np.array_equal(a, b), float(np.max(np.abs(a - b)))
    print(f"viewer: {len(a)} samples of 4 lines equal in the renamed scene "
          f"(payload heave last {a[-1, 2]:+.5f} m, tension {a[-1, 4]:.3f} kN)")

    # The report's series.
    series = []
    for path, name in ((scene, "a"), (renamed, "b")):
        scenario = os.path.join(tmp, f"{name}.yaml")
        with open(scenario, "w") as f:
            f.write(f"model: {path}\nduration: 6\nsettle: 2\n")
        out = os.path.join(tmp, name)
        subprocess.run([ahc_binary(), "run", scenario, "--out", out, "--no-render",
                        "--no-report"], check=True, capture_output=True, text=True, timeout=300)
        _, data, _, _ = report.load(out)
        series.append({k: np.asarray(data[k]) for k in ("payload_z", "piston_pos",
                                                        "cable_tension")})
    for k in series[0]:
        assert np.all(np.isfinite(series[1][k])), k
        assert np.array_equal(series[0][k], series[1][k]), k
    print(f"report: payload_z, piston_pos, cable_tension equal in the renamed run "
          f"({series[0]['payload_z'].shape[-1]} rows)")
finally:
    os.remove(renamed)
