#!/usr/bin/python3
"""The CFDEM mode's bed height against the study's unknown settings and the fluid's numerics
(docs/study.md, "The CFDEM mode"): variants of scenarios/study/validation_cfdem.toml, each run
with pellet; per run the mean of max(z + r) over t >= 3.8 s (the end of the ramp plus 2 s), its
standard deviation, dp A / W', the regime and the wall seconds, as a Markdown table.

Usage: /usr/bin/python3 analysis/study/cfdem_scan.py [--quick] [--jobs K] [--first N | --pick I,J,...] OUTDIR > table.md
  --quick: a 12 s hold instead of 60 s
  --jobs K: K runs at once (default 1)
  --first N: only the first N variants
  --pick I,J,...: only these variants (indices into the list below, from 0)
Runs from the repository's root with build/release/scenarios/pellet built (or the executable
named by the environment variable PELLET). A run whose output is already in OUTDIR is not run
again, so an interrupted scan resumes.
"""
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time

import h5py

SCENE = "scenarios/study/validation_cfdem.toml"
PELLET = os.environ.get("PELLET", "build/release/scenarios/pellet")

# (label, [fluid] keys) in the order of the table. The scene's own settings first.
VARIANTS = [
    ("the scene (porosity 1, alphaMin 0.1)", {}),
    ("porosity 3", {"cfdem_porosity": "3"}),
    ("porosity 5", {"cfdem_porosity": "5"}),
    ("porosity 5, alphaMin 0.3", {"cfdem_porosity": "5", "min_void_fraction": "0.3"}),
    ("porosity 3, trilinear sampling", {"cfdem_porosity": "3", "sampling": '"trilinear"'}),
    ("porosity 5, trilinear sampling", {"cfdem_porosity": "5", "sampling": '"trilinear"'}),
    ("porosity 5, drag every DEM step", {"cfdem_porosity": "5", "force_update": '"every_step"'}),
    ("porosity 5, d eps/dt in continuity", {"cfdem_porosity": "5", "void_fraction_rate": "true"}),
    ("porosity 5, coupling interval 200", {"cfdem_porosity": "5", "coupling_interval": "200"}),
    ("porosity 5, coupling interval 50", {"cfdem_porosity": "5", "coupling_interval": "50"}),
    ("porosity 5, coupling interval 25", {"cfdem_porosity": "5", "coupling_interval": "25"}),
    ("porosity 5, coupling interval 12", {"cfdem_porosity": "5", "coupling_interval": "12"}),
    ("porosity 5, not overlapped", {"cfdem_porosity": "5", "overlap": "false"}),
    ("porosity 5, coupling interval 25, not overlapped", {"cfdem_porosity": "5", "coupling_interval": "25",
                                                           "overlap": "false"}),
    ("porosity 3, coupling interval 25", {"cfdem_porosity": "3", "coupling_interval": "25"}),
    ("the scene, coupling interval 25", {"coupling_interval": "25"}),
    ("porosity 5, d eps/dt in continuity, coupling interval 50", {"cfdem_porosity": "5", "void_fraction_rate": "true",
                                                                   "coupling_interval": "50"}),
    ("porosity 5, d eps/dt in continuity, coupling interval 25", {"cfdem_porosity": "5", "void_fraction_rate": "true",
                                                                   "coupling_interval": "25"}),
    ("porosity 5, d eps/dt in continuity, coupling interval 12", {"cfdem_porosity": "5", "void_fraction_rate": "true",
                                                                   "coupling_interval": "12"}),
    ("porosity 5, seed 2", {"cfdem_porosity": "5", "seed": "2"}),
    ("porosity 5, model B", {"cfdem_porosity": "5", "model_type": '"B"'}),
    ("porosity 1, model B", {"model_type": '"B"'}),
]


def set_key(text, key, value):
    """The scene text with `key = value` (replacing the key's line, or added under [fluid])."""
    line = "%s = %s" % (key, value)
    if re.search(r"^%s = .*$" % key, text, flags=re.M):
        return re.sub(r"^%s = .*$" % key, line, text, count=1, flags=re.M)
    return text.replace("[fluid]\n", "[fluid]\n" + line + "\n", 1)


def variant(text, keys, hold):
    for key, value in keys.items():
        text = set_key(text, key, value)
    if hold is not None:
        text = text.replace("duration = 60.0", "duration = %g" % hold)
    return text


def run(name, text, outdir):
    scene = os.path.join(outdir, name + ".toml")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(outdir, name + ".h5")
    seconds_file = out + ".seconds"
    if not os.path.exists(out):  # pellet writes the final name only for a complete run
        t0 = time.time()
        r = subprocess.run([PELLET, "run", scene, "--out", out, "--quiet", "--threads", "1"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:  # a failed run is a result too: its first error line
            errors = [l for l in r.stderr.splitlines() if l.startswith("error")]
            return None, (errors[0] if errors else "exit %d" % r.returncode), None, time.time() - t0
        with open(seconds_file, "w") as f:
            f.write("%.1f\n" % (time.time() - t0))
    with h5py.File(out, "r") as f:
        t = f["timeseries/time"][:]
        top = f["timeseries/top"][:]
    held = t >= 3.8
    report = subprocess.run([PELLET, "analyze", out, "--window", "%g" % (t[-1] - 3.8), "--fluid-density", "1000"],
                            check=True, capture_output=True, text=True).stdout
    with open(out + ".analysis.json") as f:
        analysis = json.load(f)
    seconds = float(open(seconds_file).read()) if os.path.exists(seconds_file) else float("nan")
    return top[held].mean(), top[held].std(), analysis, seconds


def support(analysis):
    """The window's mean of dp A / W'."""
    series = analysis.get("support", {}).get("dp_over_weight", [])
    return sum(series) / len(series) if series else float("nan")


def main(outdir, quick, jobs, picked):
    os.makedirs(outdir, exist_ok=True)
    variants = [VARIANTS[k] for k in picked]
    with open(SCENE) as f:
        base = f.read()
    hold = 12.0 if quick else None
    names = [re.sub(r"\W+", "_", label).strip("_") for label, _ in variants]
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run, name, variant(base, keys, hold), outdir)
                   for name, (_, keys) in zip(names, variants)]
        results = [f.result() for f in futures]
    print("CFDEM mode (scenarios/study/validation_cfdem.toml), %s hold; H the mean of max(z + r) over "
          "t >= 3.8 s [cm] (std of H(t)); the study: 4.80 cm.\n" % ("a 12 s" if quick else "the 60 s"))
    print("| variant | H [cm] (std) | dp A / W' | regime | wall s (1 thread) |")
    print("|---|---|---|---|---|")
    for (label, _), (h, s, analysis, seconds) in zip(variants, results):
        if h is None:
            print("| %s | failed: %s | | | %.0f |" % (label, s.replace("|", "/"), seconds))
            continue
        regime = analysis.get("regime", {}).get("name", "?")
        print("| %s | %.2f (%.2f) | %.3f | %s | %.0f |" % (label, 100 * h, 100 * s, support(analysis), regime, seconds))


if __name__ == "__main__":
    args = sys.argv[1:]
    quick = "--quick" in args
    jobs, picked = 1, list(range(len(VARIANTS)))
    for flag in ("--jobs", "--first", "--pick"):
        if flag in args:
            k = args.index(flag)
            value = args[k + 1]
            del args[k:k + 2]
            if flag == "--jobs":
                jobs = int(value)
            elif flag == "--first":
                picked = list(range(int(value)))
            else:
                picked = [int(v) for v in value.split(",")]
    args = [a for a in args if a != "--quick"]
    if len(args) != 1 or any(not 0 <= k < len(VARIANTS) for k in picked):
        sys.exit(__doc__)
    main(args[0], quick, jobs, picked)
