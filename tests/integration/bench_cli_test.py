#!/usr/bin/env python3
"""`fathom bench --quick --json` (issue 18): the JSON's structure, every
benchmark present once, every ratio to the same-run baseline finite and
positive, x real time where a benchmark is a simulation step and only there,
the RK4 step's accuracy check, the machine and version; the temporary log
folder removed; bad options exit 2 with a message. No timing is asserted.
Environment: FATHOM (the binary)."""
import json
import math
import os
import subprocess
import sys
import tempfile

FATHOM = os.environ["FATHOM"]
EXPECTED = ["default_world", "closed_loop_world", "lawnmower", "lawnmower_euler", "lawnmower_rk4_large",
            "vehicles_100", "qp_allocation", "log_row", "world_load"]
STEPS = {"default_world", "closed_loop_world", "lawnmower", "lawnmower_euler", "lawnmower_rk4_large", "vehicles_100"}
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def positive(x):
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ, TMPDIR=tmp)
    r = subprocess.run([FATHOM, "bench", "--quick", "--json"], capture_output=True, text=True, env=env, timeout=300)
    check(r.returncode == 0, f"exit code {r.returncode}, stderr: {r.stderr[-2000:]}")
    check(r.stderr == "", f"stderr is not a terminal, so no progress on it: {r.stderr[-500:]!r}")
    j = json.loads(r.stdout)
    check(os.listdir(tmp) == [], f"the temporary log folder is removed: {os.listdir(tmp)}")

    version = subprocess.run([FATHOM, "version"], capture_output=True, text=True).stdout.split()[-1]
    check(j["fathom_version"] == version, f"fathom_version {j['fathom_version']} is `fathom version`'s {version}")
    m = j["machine"]
    check(isinstance(m["cpu"], str) and m["cpu"] != "", f"cpu model {m['cpu']!r}")
    check(isinstance(m["logical_cpus"], int) and m["logical_cpus"] == os.cpu_count(),
          f"logical_cpus {m['logical_cpus']} vs {os.cpu_count()}")
    check(len(m["load_average"]) == 3 and all(x >= 0 for x in m["load_average"]), "load average")
    check(j["mode"] == "quick" and j["rounds"] >= 2, f"mode {j['mode']}, rounds {j['rounds']}")

    b = j["baseline"]
    check(b["name"] == "bullet_step" and positive(b["us_per_step"]), f"baseline {b}")
    check(positive(b["x_real_time"]) and abs(b["x_real_time"] * b["us_per_step"] * 1e-6 - 1e-3) < 1e-12,
          "the baseline's x real time is 1 ms over its step time")

    names = [x["name"] for x in j["results"]]
    check(names == EXPECTED, f"benchmarks {names}")
    for x in j["results"]:
        n = x["name"]
        check(positive(x["us"]) and positive(x["us_median"]) and x["us"] <= x["us_median"], f"{n}: us {x['us']}")
        check(positive(x["ratio"]), f"{n}: ratio {x['ratio']} finite and positive")
        check(abs(x["ratio"] - x["us"] / b["us_per_step"]) <= 1e-9 * x["ratio"], f"{n}: ratio = us / baseline")
        check(x["unit"] == ("us/step" if n in STEPS else "us/call"), f"{n}: unit {x['unit']}")
        check(isinstance(x["what"], str) and len(x["what"]) > 10, f"{n}: what")
        if n in STEPS:
            check(positive(x["x_real_time"]), f"{n}: x_real_time {x['x_real_time']}")
        else:
            check(x["x_real_time"] is None, f"{n}: no x real time for a call")
    fleet = next(x for x in j["results"] if x["name"] == "vehicles_100")
    check(positive(fleet["ratio_per_vehicle_step"]) and
          abs(fleet["us_per_vehicle_step"] * 100 - fleet["us"]) <= 1e-9 * fleet["us"], "vehicles_100 per vehicle-step")

    k = j["rk4_step"]
    check(k["tolerance"] == 1e-3 and k["checked_over_s"] == 60, f"rk4 check {k}")
    steps = [c["step"] for c in k["candidates"]]
    check(steps == [0.05, 0.025, 0.01, 0.005, 0.002], f"candidate steps {steps}")
    ok = [c for c in k["candidates"] if c["error"] is not None and c["error"] <= k["tolerance"]]
    check(k["step"] == max([c["step"] for c in ok] + [0.001]), f"the chosen step {k['step']} is the largest within 0.1 %")
    check(0 <= k["error"] <= k["tolerance"], f"its error {k['error']}")
    large = next(x for x in j["results"] if x["name"] == "lawnmower_rk4_large")
    check(abs(large["x_real_time"] - k["step"] / (large["us"] * 1e-6)) <= 1e-9 * large["x_real_time"],
          "lawnmower_rk4_large's x real time is at its own step")
    # RK4's error falls with the step (order 4; the closed loop's own round-off floors it).
    errs = [c["error"] for c in k["candidates"]]
    check(all(e is not None for e in errs) and errs[0] > errs[2], f"errors {errs}")

for args, needle in ((["--bogus"], "--bogus"), (["extra"], "no positional arguments"),
                     (["--worlds", "/nonexistent"], "--worlds DIR")):
    r = subprocess.run([FATHOM, "bench"] + args, capture_output=True, text=True, timeout=60)
    check(r.returncode == 2, f"bench {args}: exit {r.returncode}")
    check(needle in r.stderr, f"bench {args}: message {r.stderr!r}")
r = subprocess.run([FATHOM, "bench", "--help"], capture_output=True, text=True, timeout=60)
check(r.returncode == 0 and "usage: fathom bench" in r.stdout, "bench --help")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("fathom bench: JSON structure and ratios ok")
