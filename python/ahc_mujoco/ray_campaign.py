"""The Ray engine of `ahc campaign` (ahc calls it; it is not meant to be run by hand).

ahc validates the campaign and writes one pack per pending case (the base scenario's text, the
case's keys, the model and the sea record as files). This driver ships this build's ahc, its
plugin and libmujoco to the cluster as the tasks' working_dir, runs each pack as a Ray task
(`ahc case -` on a worker) and writes each record into the campaign's cases/ folder as it
arrives, so that a killed campaign resumes where it stopped. ahc then assembles campaign.csv.

The workers need the Debian runtime libraries ahc links (yaml-cpp, tinyxml2, libpng, OSMesa,
Ipopt): the same image as this machine's.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def stage(build, dst):
    """bin/ahc, lib/libahc_plugin.so and lib/libmujoco.so.*: what a worker runs (relocatable:
    the binaries find their libraries through $ORIGIN)."""
    os.makedirs(os.path.join(dst, "bin"))
    os.makedirs(os.path.join(dst, "lib"))
    shutil.copy2(os.path.join(build, "bin", "ahc"), os.path.join(dst, "bin", "ahc"))
    libs = [os.path.join(build, "lib", "libahc_plugin.so")]
    libs += glob.glob(os.path.join(build, "lib", "libmujoco.so*"))
    for lib in libs:
        shutil.copy2(lib, os.path.join(dst, "lib"))


def run_case(pack_text):
    """A worker: the pack through the shipped ahc. Returns (rc, stdout, stderr)."""
    ahc = os.path.join(os.getcwd(), "bin", "ahc")
    # An unpacked working_dir may lose the executable bit.
    if not os.access(ahc, os.X_OK):
        os.chmod(ahc, 0o755)
    p = subprocess.run([ahc, "case", "-"], input=pack_text, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def error_record(pack, message):
    """The record of a case whose worker failed: in the record format of ahc (case.h)."""
    return json.dumps({"case": pack["case"], "error": message, "keys": pack["keys"],
                       "results": None, "wall_time": 0.0}, indent=2) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--packs", required=True, help="one JSON pack per line")
    ap.add_argument("--records", required=True, help="the campaign's cases/ folder")
    ap.add_argument("--build", required=True, help="the build folder holding bin/ and lib/")
    ap.add_argument("--address", default=None, help="Ray cluster address (default: a local one)")
    ap.add_argument("--jobs", type=int, default=None, help="CPUs of a local cluster")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    try:
        import ray
    except ImportError:
        sys.exit("ray_campaign: the ray package is missing (scripts/bootstrap installs it)")

    with open(args.packs) as f:
        lines = [line for line in f.read().splitlines() if line.strip()]
    packs = [json.loads(line) for line in lines]
    with tempfile.TemporaryDirectory(prefix="ahc_ray_") as bundle:
        stage(args.build, bundle)
        env = {"working_dir": bundle}
        if args.address:
            ray.init(address=args.address, runtime_env=env, log_to_driver=False,
                     logging_level="ERROR")
        else:
            ray.init(num_cpus=args.jobs, runtime_env=env, log_to_driver=False,
                     logging_level="ERROR", include_dashboard=False)
        task = ray.remote(num_cpus=1, max_retries=2)(run_case)
        pending = {task.remote(line): pack for line, pack in zip(lines, packs)}
        done, start = 0, time.monotonic()
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                pack = pending.pop(ref)
                name = os.path.join(args.records, "%05d.json" % pack["case"])
                try:
                    rc, out, err = ray.get(ref)
                    text = out if rc == 0 else error_record(
                        pack, "worker: ahc case exited %d: %s" % (rc, err.strip()[-500:]))
                except Exception as e:  # a task lost with its node: recorded, the rest go on
                    text = error_record(pack, "worker: %s" % (str(e).strip().splitlines() or
                                                              ["task failed"])[-1])
                write_atomically(name, text)
                done += 1
                if not args.quiet:
                    elapsed = time.monotonic() - start
                    eta = elapsed / done * (len(packs) - done)
                    print("campaign (ray) %d/%d cases, ETA %.0f s" % (done, len(packs), eta),
                          file=sys.stderr, flush=True)
        ray.shutdown()


if __name__ == "__main__":
    main()
