"""Bad input on every surface (CTest Python.BadInputs, issue #37): scenario keys and files, heave
records, RAO tables, the plugins' MJCF attributes, campaign files, `predict`, `study ideal`,
`params` and the command line. Each must be refused with a message (exit 2, or 4 for outputs,
64 for the command line): never a crash, a hang, exit 0 (a silent accept, or garbage as a
result) or exit 70 (an internal error). Prints the table of every case and its outcome.

usage: test_bad_inputs.py [--table]   (--table: the markdown table only)
"""
import os
import shutil
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ahc = os.path.abspath(os.environ.get("AHC_BIN", os.path.join(root, "build", "bin", "ahc")))
scenarios = os.path.join(root, "models", "scenarios")
models = os.path.join(root, "models")
tmp = tempfile.mkdtemp(prefix="ahc_bad_inputs_")
default = os.path.join(scenarios, "default.yaml")
deep = os.path.join(scenarios, "deep.yaml")
six = os.path.join(scenarios, "six_dof.yaml")


def write(name, text, mode="w"):
    path = os.path.join(tmp, name)
    with open(path, mode) as f:
        f.write(text)
    return path


def record(name, rows, header="t,z"):
    return write(name, header + "\n" + "".join(f"{r}\n" for r in rows))


def sine(n=4000, dt=0.05, a=0.2, offset=0.0):
    import math
    return [f"{i * dt:.6f},{offset + a * math.sin(2 * math.pi * i * dt / 8):.9f}" for i in range(n)]


def edited_scene(name, old, new):
    xml = open(os.path.join(models, "ahc_scene.xml")).read()
    assert old in xml, old
    path = write(name, xml.replace(old, new, 1))
    if not os.path.exists(os.path.join(tmp, "rao")):
        shutil.copytree(os.path.join(models, "rao"), os.path.join(tmp, "rao"))
    return path


def scenario_for(model, extra=""):
    return write(os.path.basename(model) + ".yaml", f"model: {model}\nduration: 2\nsettle: 0\n"
                 + extra)


def run(scenario, *sets):
    args = [ahc, "run", scenario, "--out", os.path.join(tmp, "out"), "--no-render",
            "--no-report"]
    for s in sets:
        args += ["--set", s]
    return args


def campaign(text):
    n = len(cases)
    path = write(f"campaign_{n}.yaml", f"base: {{scenario: {default}, duration: 2, settle: 0}}\n" +
                 text)
    return [ahc, "campaign", path, "--out", os.path.join(tmp, f"campaign_out_{n}"), "--no-plots"]


def rao(mutate):
    lines = open(os.path.join(models, "rao", "supply_vessel.csv")).read().split("\n")
    head = next(i for i, l in enumerate(lines) if l.startswith("period,direction"))
    return write(f"rao_{len(cases)}.csv", "\n".join(mutate(lines, head)))


def cell(lines, head, index, value):
    row = lines[head + 1].split(",")
    row[index] = value
    lines[head + 1] = ",".join(row)
    return lines


# (surface, what is wrong, command)
cases = []
add = lambda surface, what, args: cases.append((surface, what, args))

# Scenario keys, through --set on the default scenario (its own keys are fine).
for key, value, what in [
        ("duration", "-1", "negative duration"), ("duration", "0", "zero duration"),
        ("duration", "nan", "NaN duration"), ("duration", "1e9", "duration past its range"),
        ("duration", "1e-9", "duration below a step"), ("settle", "-5", "negative settle"),
        ("settle", "70", "settle past the duration"), ("log.interval", "0", "zero log interval"),
        ("log.interval", "0.0015", "log interval not a multiple of the step"),
        ("render.fps", "0", "zero frame rate"), ("render.width", "10", "frame too narrow"),
        ("render.height", "99999", "frame too tall"), ("render.quality", "ultra", "unknown quality"),
        ("render.threads", "99", "too many render threads"),
        ("controller.kind", "pid", "unknown controller"),
        ("controller.prediction", "maybe", "prediction neither on nor off"),
        ("mru.delay", "-0.1", "negative MRU delay"), ("mru.delay", "100", "MRU delay of 100 s"),
        ("mru.noise", "-1", "negative MRU noise"), ("mru.kind", "gps", "unknown MRU kind"),
        ("mru.position", "[1, 2]", "MRU position of two numbers"),
        ("mru.position", "[a, b, c]", "MRU position not numbers"),
        ("mru.position", "[1000, 0, 0]", "MRU 1 km away"),
        ("payload.mass", "0", "massless payload"), ("payload.mass", "-5", "negative mass"),
        ("payload.mass", "1e7", "payload past its range"),
        ("payload.mass", "1e5", "payload beyond the cylinder"),
        ("valve.kind", "saw", "unknown valve command"),
        ("valve.amplitude", "2", "valve amplitude past 1"), ("fault.kind", "fire", "unknown fault"),
        ("fault.time", "-1", "negative fault time"),
        ("fault.duration", "3", "fault duration without a fault"),
        ("sea.kind", "tsunami", "unknown sea kind"), ("sea.amplitude", "-0.1", "negative amplitude"),
        ("sea.amplitude", "11", "amplitude past its range"), ("sea.period", "0.5", "period too short"),
        ("sea.ramp", "-1", "negative ramp"), ("sea.direction", "400", "direction past 360"),
        ("sea.hs", "2", "an irregular key on a regular sea"),
        ("sea.max_acceleration", "0", "plausibility bound of zero"),
        ("monitor.tension_fraction", "2", "monitor looser than breaking"),
        ("monitor.path_jump", "0", "zero path jump"), ("vessel.motion", "spin", "unknown motion"),
        ("foo", "1", "unknown key"), ("sea", "5", "a section given a value"),
        ("sea.kind.x", "1", "a value given a mapping")]:
    add("scenario key", f"{key}={value}: {what}", run(default, f"{key}={value}"))
add("scenario key", "sea.hs=-1 on an irregular sea", run(default, "sea.kind=irregular", "sea.hs=-1"))
add("scenario key", "sea.tp=1 (below its range)", run(default, "sea.kind=irregular", "sea.tp=1"))
add("scenario key", "sea.gamma=0.5", run(default, "sea.kind=irregular", "sea.gamma=0.5"))
add("scenario key", "sea.seed=-1", run(default, "sea.kind=irregular", "sea.seed=-1"))
add("scenario key", "sea.components=0", run(default, "sea.kind=irregular", "sea.components=0"))
add("scenario key", "band_high not above band_low",
    run(default, "sea.kind=irregular", "sea.band_low=1", "sea.band_high=1"))
add("scenario key", "Hs 8 m at Tp 3 s (breaks)",
    run(default, "sea.kind=irregular", "sea.hs=8", "sea.tp=3"))
add("scenario key", "sea.spectrum=pm (unknown)",
    run(default, "sea.kind=irregular", "sea.spectrum=pm"))
add("scenario key", "sea.gamma on a Torsethaugen sea (its gamma is derived)",
    run(default, "sea.kind=irregular", "sea.spectrum=torsethaugen", "sea.gamma=2"))
add("scenario key", "sea.swell_hs on a Torsethaugen sea (its swell is derived)",
    run(default, "sea.kind=irregular", "sea.spectrum=torsethaugen", "sea.swell_hs=1"))
add("scenario key", "sea.sigma_a on an Ochi-Hubble sea",
    run(default, "sea.kind=irregular", "sea.spectrum=ochi_hubble", "sea.sigma_a=0.1"))
add("scenario key", "sea.lambda on a JONSWAP sea", run(default, "sea.kind=irregular", "sea.lambda=2"))
add("scenario key", "sea.lambda=0.1 (below its range)",
    run(default, "sea.kind=irregular", "sea.spectrum=ochi_hubble", "sea.lambda=0.1"))
add("scenario key", "an Ochi-Hubble swell that breaks (Hs 9 m at 5 s)",
    run(default, "sea.kind=irregular", "sea.spectrum=ochi_hubble", "sea.swell_hs=9",
        "sea.swell_tp=5"))
add("scenario key", "sea.swell_direction_offset=270", run(default, "sea.kind=irregular",
                                                           "sea.swell_direction_offset=270"))
add("scenario key", "metrics.ideal=maybe", run(default, "metrics.ideal=maybe"))
add("scenario key", "metrics.ideal_dt=0", run(default, "metrics.ideal=on", "metrics.ideal_dt=0"))
add("scenario key", "metrics.ideal on 10^6 s at 0.01 s (a QP of 10^8 samples)",
    run(default, "metrics.ideal=on", "metrics.ideal_dt=0.01", "duration=1000000"))
add("scenario key", "rope.length=0.5 on the deep scene", run(deep, "rope.length=0.5"))
add("scenario key", "rope.segments=0", run(deep, "rope.segments=0"))
add("scenario key", "rope.diameter=1", run(deep, "rope.diameter=1"))
add("scenario key", "rope.mass_per_length=500 (no wire rope)", run(deep, "rope.mass_per_length=500"))
add("scenario key", "vessel.rao_file missing", run(six, "vessel.rao_file=/nonexistent.csv"))
add("scenario key", "sea.file of a missing file",
    run(default, "sea.kind=file", "sea.file=/nonexistent.csv"))
add("scenario key", "sea.file is /dev/zero", run(default, "sea.kind=file", "sea.file=/dev/zero"))
add("scenario key", "sea.file is a folder", run(default, "sea.kind=file", f"sea.file={tmp}"))
add("command line", "--set without =", [ahc, "run", default, "--out", tmp + "/o", "--set", "x"])
add("command line", "--set =1", [ahc, "run", default, "--out", tmp + "/o", "--set", "=1"])
add("command line", "run without --out", [ahc, "run", default])
add("command line", "an unknown command", [ahc, "fly"])
add("command line", "--out empty", [ahc, "run", default, "--out", ""])

# Scenario files.
for name, text, what in [
        ("empty.yaml", "", "an empty file"), ("list.yaml", "[1, 2, 3]\n", "a list, not a mapping"),
        ("nomodel.yaml", "model: ../nope.xml\n", "a model that is not there"),
        ("listdur.yaml", f"model: {models}/ahc_scene.xml\nduration: [1, 2]\n", "duration a list"),
        ("dup.yaml", f"model: {models}/ahc_scene.xml\nduration: 2\nduration: 3\n", "a key twice"),
        ("tabs.yaml", "model: x\n\tduration: 2\n", "tab-indented YAML"),
        ("null.yaml", "model:\n", "model with no value"),
        ("mapmodel.yaml", "model: {a: 1}\n", "model a mapping")]:
    add("scenario file", what, [ahc, "run", write(name, text), "--out", tmp + "/o", "--no-render"])
add("scenario file", "binary garbage",
    [ahc, "run", write("garbage.yaml", bytes(range(256)) * 4, "wb"), "--out", tmp + "/o"])
big = os.path.join(tmp, "big.yaml")
with open(big, "w") as f:
    f.write("# " + "x" * (17 << 20) + "\n")
add("scenario file", "a 17 MB scenario", [ahc, "run", big, "--out", tmp + "/o"])

# Heave records (sea.file).
def file_sea(name, rows, what, header="t,z", duration=50):
    path = record(name, rows, header)
    add("heave record", what, run(default, "sea.kind=file", f"sea.file={path}",
                                  f"duration={duration}"))

file_sea("head.csv", [], "header only")
file_sea("text.csv", ["0,a", "1,b"], "values not numbers")
file_sea("back.csv", ["0,0", "2,0", "1,0"] + sine()[60:], "time going back")
file_sea("nanz.csv", sine()[:100] + ["5.00,nan"] + sine()[101:], "a NaN sample")
file_sea("three.csv", ["0,0,0", "1,0,0"], "three columns", "t,z,w")
file_sea("short.csv", sine(200), "shorter than the run")
file_sea("jump.csv", sine()[:300] + ["15.001,5"] + sine()[301:], "a 5 m jump in 1 ms")
file_sea("dup.csv", ["0,0", "0,0.1"] + sine()[2:], "a repeated time")
file_sea("header.csv", sine(), "the wrong header", "time,heave")

# RAO tables.
def rao_case(what, mutate):
    add("RAO table", what, run(six, f"vessel.rao_file={rao(mutate)}", "duration=2",
                               "settle=0"))

rao_case("a missing column", lambda l, h: [l[h].rsplit(",", 2)[0]] + [r.rsplit(",", 2)[0]
                                                                     for r in l[h + 1:] if r])
rao_case("a negative amplitude", lambda l, h: cell(l, h, 2, "-1"))
rao_case("a cell not a number", lambda l, h: cell(l, h, 4, "x"))
rao_case("a heave RAO of 50 m/m", lambda l, h: cell(l, h, 6, "50"))
rao_case("one period only", lambda l, h: l[:h + 1] + [r for r in l[h + 1:] if r.startswith(
    l[h + 1].split(",")[0] + ",")])

# The plugins' MJCF attributes.
for name, old, new, what in [
        ("bore.xml", 'key="bore_diameter" value="0.09"', 'key="bore_diameter" value="-1"',
         "negative bore"),
        ("rodbig.xml", 'key="rod_diameter" value="0.063"', 'key="rod_diameter" value="0.1"',
         "rod wider than the bore"),
        ("ea.xml", 'key="ea" value="4e7"', 'key="ea" value="0"', "rope EA of 0"),
        ("k1.xml", 'key="k1" value="4"', 'key="k1" value="nan"', "a NaN gain"),
        ("bounds.xml", 'key="position_min" value="-0.12"', 'key="position_min" value="0.2"',
         "position_min above position_max"),
        ("unknown.xml", 'key="k1" value="4"', 'key="k1" value="4"/><config key="k9" value="1"',
         "an unknown attribute"),
        ("empty.xml", 'key="k1" value="4"', 'key="k1" value=""', "an empty value"),
        ("joint.xml", 'key="joint" value="vessel_heave"', 'key="joint" value="nope"',
         "the vessel on a joint that is not there"),
        ("ts.xml", 'timestep="0.001"', 'timestep="0.05"', "a timestep too large for the rope"),
        ("grav.xml", 'gravity="0 0 -9.81"', 'gravity="9.81 0 0"', "gravity along x")]:
    add("MJCF attribute", what, run(scenario_for(edited_scene(name, old, new))))
add("MJCF file", "malformed XML", run(scenario_for(write("bad.xml", "<mujoco><worldbody>"))))
add("MJCF file", "root not <mujoco>", run(scenario_for(write("root.xml", "<robot/>"))))

# Campaign files.
for text, what in [
        ("criteria: {a: endstop_hits == 0}\n", "no sweep"),
        ("sweep: {grid: {sea.amplitude: 0.1}}\n", "a grid value not a list"),
        ("sweep: {grid: {sea.amplitude: [0.1]}}\ncriteria: {a: endstop_hits ~ 0}\n",
         "a criterion without an operator"),
        ("sweep: {grid: {sea.amplitude: [0.1]}}\ncriteria: {a: nothing <= 1}\n",
         "a criterion on no metric"),
        ("sweep: {random: {count: 3, ranges: {sea.amplitude: [0.3, 0.1]}}}\n",
         "a random range upside down"),
        ("sweep: {random: {count: 3, ranges: {sea.kind: [0, 1]}}}\n", "a random range on text"),
        ("sweep: {grid: {sea.amplitude: [0.1]}}\nkeep: {cases: [5]}\n", "keep a case not there"),
        ("sweep: {grid: {sea.amplitude: [0.1]}}\nplot: {x: sea.hs}\n", "plot a key not swept"),
        ("sweep: {list: [5]}\n", "a list item not a mapping"),
        ("sweep: {grid: {sea.colour: [1]}}\n", "sweep an unknown key"),
        ("sweep: {random: {count: 0, ranges: {sea.amplitude: [0, 1]}}}\n", "zero random cases")]:
    add("campaign file", what, campaign(text))
add("campaign file", "no base", [ahc, "campaign", write("nobase.yaml",
                                                         "sweep: {list: [{duration: 1}]}\n"),
                                 "--out", tmp + "/c2", "--no-plots"])

# predict, study ideal, params.
good = record("good.csv", sine(6000))
add("predict", "horizon 0", [ahc, "predict", "--input", good, "--horizon", "0", "--out",
                             tmp + "/p.csv"])
add("predict", "horizon 100 s", [ahc, "predict", "--input", good, "--horizon", "100", "--out",
                                 tmp + "/p.csv"])
add("predict", "a record of uneven samples",
    [ahc, "predict", "--input", record("uneven.csv", ["0,0", "0.05,0", "0.2,0"] + sine()[5:]),
     "--horizon", "0.5", "--out", tmp + "/p.csv"])
add("predict", "an input that is not there", [ahc, "predict", "--input", "/nonexistent.csv",
                                              "--horizon", "0.5", "--out", tmp + "/p.csv"])
add("predict", "output onto the input", [ahc, "predict", "--input", good, "--horizon", "0.5",
                                         "--out", good])
add("study ideal", "dt 0", [ahc, "study", "ideal", "--input", good, "--out", tmp + "/i",
                            "--dt", "0"])
add("study ideal", "settle past the record", [ahc, "study", "ideal", "--input", good, "--out",
                                              tmp + "/i", "--settle", "1000"])
add("study ideal", "three samples", [ahc, "study", "ideal", "--input",
                                     record("three.csv", ["0,0", "1,0", "2,0"]), "--out",
                                     tmp + "/i"])
add("params", "a model that is not there", [ahc, "params", "/nonexistent.xml"])
add("output", "--out onto /dev/full", [ahc, "predict", "--input", good, "--horizon", "0.5",
                                       "--out", "/dev/full"])
add("output", "--out under /proc", [ahc, "run", default, "--out", "/proc/ahc_bad",
                                    "--no-render", "--no-report"])


def classify(args):
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=60, cwd=tmp,
                           errors="replace")
    except subprocess.TimeoutExpired:
        return "hang", ""
    lines = p.stderr.strip().splitlines()
    errors = [l for l in lines if l.startswith("error")]
    message = (errors or lines or [""])[0]
    if p.returncode < 0 or p.returncode >= 128:
        return f"crash ({p.returncode})", message
    if p.returncode == 0:
        return "accepted (exit 0)", (p.stdout.strip().splitlines() or [""])[-1]
    if p.returncode == 70:
        return "internal error (exit 70)", message
    if not message:
        return f"exit {p.returncode} without a message", ""
    return f"refused (exit {p.returncode})", message


rows, bad = [], 0
for surface, what, args in cases:
    outcome, message = classify(args)
    ok = outcome.startswith("refused")
    bad += not ok
    rows.append((surface, what, outcome, message))
table_only = "--table" in sys.argv
print("| # | surface | bad input | outcome | message |\n|---|---|---|---|---|")
for i, (surface, what, outcome, message) in enumerate(rows, 1):
    short = message.replace("|", "\\|")
    short = short[:140] + ("..." if len(short) > 140 else "")
    print(f"| {i} | {surface} | {what} | {outcome} | {short} |")
shutil.rmtree(tmp, ignore_errors=True)
print(f"\n{len(rows)} bad inputs: {len(rows) - bad} refused by name, {bad} not")
if not table_only:
    sys.exit(1 if bad else 0)
