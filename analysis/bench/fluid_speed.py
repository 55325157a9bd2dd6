#!/usr/bin/python3
"""Wall time of the study's 3D fluid scenes at their settings and at the settings they replace,
alternating in one invocation (the machine is shared: only ratios within one invocation
compare). Each run is the whole process, `pellet run` of a shortened scene (settle 1 s, ramp
0.8 s, a hold of --hold seconds), with --threads 1 and 2.

Usage: /usr/bin/python3 analysis/bench/fluid_speed.py [--hold S] [--repeat K] > table.md
Runs from the repository's root with build/release/scenarios/pellet (or $PELLET).
"""
import os
import re
import subprocess
import sys
import tempfile
import time

PELLET = os.environ.get("PELLET", "build/release/scenarios/pellet")
CFDEM = "scenarios/study/validation_cfdem.toml"

# (label, scene, [fluid] keys replaced or added, threads)
CASES = [
    ("CFDEM mode, ARK adaptive + two-level pressure (before)", CFDEM,
     {"predictor": '"imex_rk"', "pressure_preconditioner": '"two_level"'}, 2),
    ("CFDEM mode, implicit Euler + multigrid (the scene)", CFDEM, {}, 2),
    ("CFDEM mode, implicit Euler + multigrid, 1 thread", CFDEM, {}, 1),
    ("CFDEM mode, N = 300", CFDEM, {"count": "300", "z_max": "0.30"}, 2),
    ("CFDEM mode, coupling interval 200", CFDEM, {"coupling_interval": "200"}, 2),
]


def set_key(text, key, value):
    line = "%s = %s" % (key, value)
    if re.search(r"^%s = .*$" % key, text, flags=re.M):
        return re.sub(r"^%s = .*$" % key, line, text, count=1, flags=re.M)
    return text.replace("[fluid]\n", "[fluid]\n" + line + "\n", 1)


def timed_run(scene_text, threads, workdir, name):
    scene = os.path.join(workdir, name + ".toml")
    with open(scene, "w") as f:
        f.write(scene_text)
    out = os.path.join(workdir, name + ".h5")
    t0 = time.time()
    subprocess.run([PELLET, "run", scene, "--out", out, "--quiet", "--threads", str(threads)], check=True,
                   stdout=subprocess.DEVNULL)
    return time.time() - t0


def main(hold, repeat):
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    flow = 1.8 + hold
    walls = {label: [] for label, *_ in CASES}
    with tempfile.TemporaryDirectory() as workdir:
        for k in range(repeat):
            for i, (label, path, keys, threads) in enumerate(CASES):
                with open(path) as f:
                    text = f.read().replace("duration = 60.0", "duration = %g" % hold)
                for key, value in keys.items():
                    text = set_key(text, key, value)
                walls[label].append(timed_run(text, threads, workdir, "case%d_%d" % (i, k)))
                print("  %s: %.1f s" % (label, walls[label][-1]), file=sys.stderr)
    base = min(walls[CASES[0][0]])
    print("Commit %s, %g s of flow per run (settle 1 s, ramp 0.8 s, hold %g s), whole process, best of %d "
          "alternating runs.\n" % (commit, flow, hold, repeat))
    print("| case | threads | wall s | x slower than real time | speed-up over the first |")
    print("|---|---|---|---|---|")
    for label, _, _, threads in CASES:
        w = min(walls[label])
        print("| %s | %d | %.1f | %.2f | %.2f |" % (label, threads, w, w / flow, base / w))


if __name__ == "__main__":
    args = sys.argv[1:]
    hold, repeat = 3.0, 1
    if "--hold" in args:
        hold = float(args[args.index("--hold") + 1])
    if "--repeat" in args:
        repeat = int(args[args.index("--repeat") + 1])
    main(hold, repeat)
