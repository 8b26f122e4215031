#!/usr/bin/python3
"""The bundled fleet (datasets/fleet, generate_fleet.py, fleet_truth.toml).

  fleet_test.py MAGLEV reproduce
      the committed generator, with the built maglev, writes the committed traces, truths.csv
      and fleet.toml;
  fleet_test.py MAGLEV run parallel|slurm
      scripts/fleet.sh runs the whole path (maglev batch plan -> GNU parallel -j2 or sbatch --wait
      -> maglev report --fleet) into a scratch folder; then: each job wrote its own results file
      from its own trace, the report exits 1 and flags the drifting rig of fleet_truth.toml and
      only it, that rig heads the fleet table, and its drift in sigma agrees with the truth's
      change divided by the reported sigma. (The slurm part needs running daemons:
      tests/cli/slurm_test.sh starts them.)
"""
import glob
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import tomllib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FLEET = os.path.join(ROOT, "datasets", "fleet")
failures = []
passed = 0


def check(ok, what):
    global passed
    print(("ok    " if ok else "FAIL  ") + what)
    if ok:
        passed += 1
    else:
        failures.append(what)


def numbers(path):
    """The data rows of a CSV as lists of floats (empty cell = NaN), comment lines dropped."""
    rows = []
    with open(path) as f:
        for ln in f:
            if ln.startswith("#") or not ln.strip():
                continue
            rows.append(ln.rstrip("\n").split(","))
    return rows


def reproduce(maglev, cfg):
    # Bit-identical on the build that wrote them; elsewhere the simulated part may move by
    # rounding (DOP853 at rtol 1e-8 on another compiler), which at 9 significant digits can turn
    # the last digit: a cell may differ by 2e-9 of its value (relative), far below the noise
    # (0.05 A on currents of ~20 A is 2.5e-3).
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([sys.executable, os.path.join(FLEET, "generate_fleet.py"), maglev, "--out-dir", work],
                       check=True, stdout=subprocess.DEVNULL)
        names = ["truths.csv", "fleet.toml"] + ["traces/%s/%s/switch_on.csv" % (r, d)
                                                for r in cfg["rigs"] for d in cfg["dates"]]
        for name in names:
            committed, fresh = os.path.join(FLEET, name), os.path.join(work, name)
            if open(committed, "rb").read() == open(fresh, "rb").read():
                check(True, "%s: regenerated bit for bit" % name)
                continue
            if not name.endswith("switch_on.csv"):
                check(False, "%s: differs from what the generator writes" % name)
                continue
            a, b = numbers(committed), numbers(fresh)
            worst = math.inf
            if len(a) == len(b) and a[0] == b[0] and all(len(x) == len(y) for x, y in zip(a, b)):
                worst = 0.0
                for x, y in zip(a[1:], b[1:]):
                    for u, v in zip(x, y):
                        if (u == "") != (v == ""):
                            worst = math.inf
                        elif u:
                            worst = max(worst, abs(float(u) - float(v)) / max(abs(float(u)), 1e-300))
            check(worst <= 2e-9, "%s: regenerated within %.1e of each cell (limit 2e-9)" % (name, worst))
    # The trace count and size promised in README.md: 6 x 3 files, a few hundred KB in all.
    traces = glob.glob(os.path.join(FLEET, "traces", "*", "*", "*.csv"))
    size = sum(os.path.getsize(p) for p in traces)
    check(len(traces) == len(cfg["rigs"]) * len(cfg["dates"]) and size < 500e3,
          "%d traces, %.0f KB in all (expected %d, < 500 KB)" % (len(traces), size / 1e3,
                                                              len(cfg["rigs"]) * len(cfg["dates"])))


def run(maglev, engine, cfg):
    rigs, dates, drift = cfg["rigs"], cfg["dates"], cfg["drift"]
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "results")
        cmd = ["bash", os.path.join(ROOT, "scripts", "fleet.sh"), "--jobs", "2"] + (["--slurm"] if engine == "slurm" else [])
        p = subprocess.run(cmd + [out], env=dict(os.environ, MAGLEV=maglev), capture_output=True, text=True,
                           timeout=600)
        print(p.stdout + p.stderr)
        # Exit 1 is a drift (docs/fleets.md); anything else is a failure of the path.
        check(p.returncode == 1, "scripts/fleet.sh --%s exits 1 (a drift), got %d" % (engine, p.returncode))
        jobs = open(os.path.join(out, "jobs.txt")).read().splitlines()
        check(len(jobs) == len(rigs) * len(dates), "%d jobs planned (expected %d)" % (len(jobs), len(rigs) * len(dates)))

        # Each job wrote its own results file, a fit of its own trace (and of no other).
        fits = {}
        for rig in rigs:
            for date in dates:
                path = os.path.join(out, rig, date, "identify.json")
                if not os.path.exists(path):
                    check(False, "%s %s: no results file %s" % (rig, date, path))
                    continue
                doc = json.load(open(path))
                traces = [i["path"] for i in doc["inputs"] if i["path"].endswith(".csv")]
                own = os.path.join(FLEET, "traces", rig, date, "switch_on.csv")
                check(traces == [own], "%s %s: results file fitted its own trace only (%s)" % (rig, date, traces))
                fits[(rig, date)] = doc["parameters"]
        check(len(fits) == len(jobs), "%d results files for %d jobs" % (len(fits), len(jobs)))
        if engine == "slurm":
            # One Slurm output file per array task (#SBATCH --output=<out>/slurm-%A_%a.out).
            tasks = glob.glob(os.path.join(out, "slurm-*_*.out"))
            check(len(tasks) == len(jobs), "%d Slurm array task outputs (expected %d)" % (len(tasks), len(jobs)))

        # The drifting rig, and only it, is flagged; its drifted parameter only.
        flagged = re.findall(r"^DRIFT (\S+) (\S+): .*, (\S+) sigma$", p.stdout, re.M)
        check([(r, q) for r, q, _ in flagged] == [(drift["rig"], drift["parameter"])],
              "DRIFT lines flag %s %s only (got %s)" % (drift["rig"], drift["parameter"], flagged))
        html = open(os.path.join(out, "fleet.html")).read()
        table = html[html.find('id="fleet-table"'):]
        table = table[:table.find("</table>")]
        first = re.search(r"<td[^>]*>(rig-[^<]*)</td>", table)
        check(first is not None and first.group(1) == drift["rig"],
              "the fleet table opens on %s (got %s)" % (drift["rig"], first and first.group(1)))
        check(table.count(">DRIFTED<") == 1 and table.count(">steady<") == len(rigs) - 1,
              "one DRIFTED row, %d steady rows" % (len(rigs) - 1))

        # The drift in sigma against the truth. Independent expectation: the truth's change of
        # the parameter (fleet_truth.toml, latest date minus first) over the combined reported
        # sigma sqrt(s_first^2 + s_latest^2). The two estimates' errors are independent
        # N(0, s^2) when the sigmas are honest (the traces come from the fitted model class with
        # white noise of the --noise given), so reported - expected ~ N(0, 1): |.| < 4 with
        # probability 0.99994.
        if flagged and (drift["rig"], dates[0]) in fits and (drift["rig"], dates[-1]) in fits:
            a = fits[(drift["rig"], dates[0])][drift["parameter"]]
            b = fits[(drift["rig"], dates[-1])][drift["parameter"]]
            sigma = math.hypot(a["std_error"], b["std_error"])
            expected = (drift["change"][-1] - drift["change"][0]) / sigma
            reported = float(flagged[0][2])
            check(abs(reported - expected) < 4.0,
                  "%s %s drift %.2f sigma, truth's change / reported sigma %.2f (tolerance 4)"
                  % (drift["rig"], drift["parameter"], reported, expected))


def main():
    maglev = os.path.abspath(sys.argv[1])
    with open(os.path.join(FLEET, "fleet_truth.toml"), "rb") as f:
        cfg = tomllib.load(f)
    if sys.argv[2] == "reproduce":
        reproduce(maglev, cfg)
    elif sys.argv[2] == "run" and sys.argv[3] in ("parallel", "slurm"):
        run(maglev, sys.argv[3], cfg)
    else:
        sys.exit("usage: fleet_test.py MAGLEV reproduce | run parallel|slurm")
    print("%d checks passed, %d failed" % (passed, len(failures)))
    sys.exit(1 if failures or not passed else 0)


if __name__ == "__main__":
    main()
