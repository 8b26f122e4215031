#!/usr/bin/python3
"""Writes the bundled fleet of this folder (README.md) from fleet_truth.toml:

  * truths.csv: each rig's truth on each date (the nominal design with a seeded manufacturing
    spread; the drifting rig's R1 raised by drift.change on each date);
  * traces/<rig>/<date>/switch_on.csv: `maglev simulate` of that truth (noise-free, eq 12 M(z),
    the model class maglev identify fits) with white noise on i1 and z added here;
  * fleet.toml: the manifest of `maglev batch plan` (one identify per rig and date).

The output is bit-reproducible: numpy's seeded Generator (PCG64); floats written with 9
significant digits (the noise is 1e5 times larger than the rounding).

Run from anywhere (the default maglev is build/cli/maglev of this checkout):
  /usr/bin/python3 generate_fleet.py [MAGLEV] [--out-dir DIR]
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PARAMETERS = ("R1", "l1", "R2", "beta")  # the spread parameters, in draw order


def fmt(x):
    return "%.9g" % x


def read_csv(path):
    """Columns by name; an empty cell becomes NaN."""
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(c) if c else math.nan for c in ln.split(",")] for ln in lines[1:]])
    return {name: data[:, k] for k, name in enumerate(names)}


def truths(cfg, nominal):
    """{(rig, date): {parameter: value}}: nominal (1 + sd w) per rig, plus the drift."""
    rng = np.random.default_rng(cfg["seed"])
    out = {}
    for rig in cfg["rigs"]:
        w = {p: rng.standard_normal() for p in PARAMETERS}
        for k, date in enumerate(cfg["dates"]):
            values = {p: nominal[p] * (1.0 + cfg["spread"][p] * w[p]) for p in PARAMETERS}
            if rig == cfg["drift"]["rig"]:
                values[cfg["drift"]["parameter"]] += cfg["drift"]["change"][k]
            out[(rig, date)] = values
    return out


def model_text(nominal_text, values):
    """The nominal model file with the parameters' lines replaced (their comments dropped)."""
    text = nominal_text
    for p, v in values.items():
        text, n = re.subn(r"^%s\s*=.*$" % re.escape(p), "%s = %s" % (p, repr(v)), text, flags=re.M)
        if n != 1:
            sys.exit("generate_fleet: %s is not one line of the nominal model" % p)
    return "# a fleet rig's truth, generate_fleet.py (not a data sheet)\n" + text


def write_trace(maglev, cfg, model, path, seed, work):
    s, noise = cfg["sampling"], cfg["noise"]
    sim = os.path.join(work, "sim.csv")
    subprocess.run([maglev, "simulate", "--model", model, "--duration", fmt(s["duration"]), "--rate", fmt(s["rate"]),
                    "--z-rate", fmt(s["z_rate"]), "--channels", "v,i1,z", "--out", sim],
                   check=True, stdout=subprocess.DEVNULL)
    tr = read_csv(sim)
    rng = np.random.default_rng(seed)
    n = len(tr["t"])
    i1 = tr["i1"] + noise["i1_sd"] * rng.standard_normal(n)
    z = tr["z"] + noise["z_sd"] * rng.standard_normal(n)  # a draw per row; rows without a frame stay empty
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("# synthetic fleet trace (not measured), generate_fleet.py: seed %s, white noise i1 %g A, z %g m\n"
                % (list(seed), noise["i1_sd"], noise["z_sd"]))
        f.write("t,v,i1,z\n")
        for k in range(n):
            zc = "" if math.isnan(z[k]) else fmt(z[k])
            f.write(fmt(tr["t"][k]) + "," + fmt(tr["v"][k]) + "," + fmt(i1[k]) + "," + zc + "\n")


def manifest(cfg):
    noise = cfg["noise"]
    lines = ["# The bundled fleet (generate_fleet.py writes this file): `maglev batch plan fleet.toml`.",
             'out = "results"', ""]
    for rig in cfg["rigs"]:
        lines += ["[[rig]]", 'name = "%s"' % rig, 'model = "%s"' % cfg["nominal"], ""]
        for date in cfg["dates"]:
            lines += ["[[rig.run]]", 'label = "%s"' % date, 'traces = ["traces/%s/%s/*.csv"]' % (rig, date), ""]
    lines += ["[[command]]", 'name = "identify"',
              'args = "--free %s --starts 1 --noise i1=%g,z=%g --threads 1"' % (cfg["fit"]["free"], noise["i1_sd"],
                                                                              noise["z_sd"])]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("maglev", nargs="?", default=os.path.join(HERE, "..", "..", "build", "cli", "maglev"))
    ap.add_argument("--out-dir", default=HERE)
    args = ap.parse_args()
    if not os.access(args.maglev, os.X_OK):
        sys.exit("generate_fleet: no maglev binary at %s (build it, or give its path)" % args.maglev)
    with open(os.path.join(HERE, "fleet_truth.toml"), "rb") as f:
        cfg = tomllib.load(f)
    nominal_path = os.path.join(HERE, cfg["nominal"])
    nominal_text = open(nominal_path).read()
    nominal = tomllib.loads(nominal_text)
    flat = {**nominal["circuit"], **nominal["mechanics"]}
    table = truths(cfg, flat)
    out = os.path.abspath(args.out_dir)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "truths.csv"), "w") as f:
        f.write("rig,date," + ",".join(PARAMETERS) + "\n")
        for (rig, date), v in table.items():
            f.write("%s,%s,%s\n" % (rig, date, ",".join(repr(v[p]) for p in PARAMETERS)))
    with tempfile.TemporaryDirectory() as work:
        for r, rig in enumerate(cfg["rigs"]):
            for d, date in enumerate(cfg["dates"]):
                model = os.path.join(work, "truth.toml")
                with open(model, "w") as f:
                    f.write(model_text(nominal_text, table[(rig, date)]))
                path = os.path.join(out, "traces", rig, date, "switch_on.csv")
                write_trace(os.path.abspath(args.maglev), cfg, model, path, (cfg["seed"], r, d), work)
                print(path)
    with open(os.path.join(out, "fleet.toml"), "w") as f:
        f.write(manifest(cfg))


if __name__ == "__main__":
    main()
