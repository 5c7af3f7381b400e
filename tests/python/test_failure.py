"""A run that leaves what the scene can physically do raises ahc_mujoco.SimulationError with the
failure metrics.json records (CTest Python.SimulationError): the rig with its rope wrapped from
the sheave straight to the hook (the path before issue #31's fix) in a beam sea, where the wrap
flips at 14.8 s."""
import os
import shutil
import tempfile

import ahc_mujoco

root = ahc_mujoco.project_root()
scene = os.path.join(root, "models", "ahc_scene.xml")
xml = open(scene).read()
line = '      <site site="sheave_exit"/>\n'
assert line in xml
with tempfile.TemporaryDirectory(prefix="ahc_failure_") as tmp:
    # With its RAO table, relative to it as beside the shipped scene.
    model = os.path.join(tmp, "wrap_flip.xml")
    with open(model, "w") as f:
        f.write(xml.replace(line, ""))
    shutil.copytree(os.path.join(root, "models", "rao"), os.path.join(tmp, "rao"))
    scenario = os.path.join(tmp, "flip.yaml")
    text = open(os.path.join(root, "models", "scenarios", "six_dof.yaml")).read()
    with open(scenario, "w") as f:
        f.write(text.replace("../ahc_scene.xml", model))
    try:
        ahc_mujoco.run(scenario, out=os.path.join(tmp, "run"), sea__kind="irregular",
                       sea__hs=0.5, sea__tp=8.5, sea__seed=4242, sea__direction=90,
                       duration=30, settle=10)
    except ahc_mujoco.SimulationError as e:
        print(f"SimulationError: {e}")
        assert e.failure is not None, "no failure record"
        assert "rope path length change" in e.failure["quantity"], e.failure
        assert abs(e.failure["time"] - 14.794) < 0.01, e.failure
        assert e.failure["unit"] == "m"
    else:
        raise AssertionError("the flipping wrap ran through")
# Bad input stays a ValueError (not a SimulationError).
try:
    ahc_mujoco.run(os.path.join(root, "models", "scenarios", "default.yaml"), sea__hs=-1)
except ahc_mujoco.SimulationError:
    raise AssertionError("bad input raised SimulationError")
except ValueError as e:
    print(f"ValueError: {e}")
print("ok")
