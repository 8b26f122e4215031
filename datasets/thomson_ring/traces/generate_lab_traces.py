#!/usr/bin/python3
"""Writes the lab-like switch-on traces of this folder from a truth richer than the model that
`maglev identify` fits (README.md says what and how much each effect matters):

  * the rig truth_lab.toml: M(z) from the coil, ring and core geometry (eqs 8-11), not eq 12;
  * a supply with 3rd and 5th harmonics, fed to `maglev simulate --supply-trace` at 100 kHz;
  * a camera with a latency and a zero offset: z_meas(t) = z(t - delay) + offset, 120 fps;
  * AR(1) (coloured) plus white noise on i1; white noise on v and z.

The supply, sensors, seeds and files are in truth_lab_sensors.toml. The output is
bit-reproducible: numpy's seeded Generator (PCG64), floats written with 17 significant digits.

Run from anywhere (the default maglev is build/cli/maglev of this checkout):
  /usr/bin/python3 generate_lab_traces.py [MAGLEV] [--out-dir DIR] [--without EFFECT,...]
--without turns effects off for a study of what each one costs a fit (same noise draws):
  geometry   (the rig truth.toml: eq 12 M(z)), harmonics, latency, offset,
  coloured   (i1 noise white with the same total sd).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
EFFECTS = ("geometry", "harmonics", "latency", "offset", "coloured")


def fmt(x):
    return "%.17g" % x


def write_supply(path, supply, V_rms, duration):
    """The supply voltage at supply.rate (s, V) on [0, duration]; returns (t, v)."""
    n = int(round(duration * supply["rate"]))
    t = np.arange(n + 1) / supply["rate"]
    w = 2.0 * math.pi * supply["f"]
    v = math.sqrt(2.0) * V_rms * (np.cos(w * t) + supply["h3"] * np.cos(3.0 * w * t + supply["phi3"]) +
                                  supply["h5"] * np.cos(5.0 * w * t + supply["phi5"]))
    with open(path, "w") as f:
        f.write("t,v\n")
        for a, b in zip(t, v):
            f.write(fmt(a) + "," + fmt(b) + "\n")
    return t, v


def read_csv(path):
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(c) for c in ln.split(",")] for ln in lines[1:]])
    return {name: data[:, k] for k, name in enumerate(names)}


def delayed(t, z, zdot, s):
    """z at times s (<= t[-1]) by cubic Hermite interpolation with the exact slopes zdot
    (error ~ h^4 z''''/384, ~1e-11 m at 5 kHz); the ring rests at z = 0 before switch-on."""
    out = np.zeros_like(s)
    h = t[1] - t[0]
    for k, sk in enumerate(s):
        if sk <= 0.0:
            continue
        j = min(int(sk / h), len(t) - 2)
        hj = t[j + 1] - t[j]
        u = (sk - t[j]) / hj
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        out[k] = h00 * z[j] + h10 * hj * zdot[j] + h01 * z[j + 1] + h11 * hj * zdot[j + 1]
    return out


def ar1(w, a, sd):
    """e_0 = sd w_0 (stationary start), e_k = a e_(k-1) + sqrt(1 - a^2) sd w_k."""
    e = np.empty_like(w)
    e[0] = sd * w[0]
    b = math.sqrt(1.0 - a * a) * sd
    for k in range(1, len(w)):
        e[k] = a * e[k - 1] + b * w[k]
    return e


def make_trace(maglev, spec, cfg, without, out_dir, work):
    supply = dict(cfg["supply"])
    if "harmonics" in without:
        supply["h3"] = supply["h5"] = 0.0
    rate, z_rate = cfg["sampling"]["rate"], cfg["sampling"]["z_rate"]
    noise, camera = cfg["noise"], cfg["camera"]
    duration, V_rms = spec["duration"], spec["V_rms"]
    model = os.path.join(HERE, "truth.toml" if "geometry" in without else "truth_lab.toml")

    supply_file = os.path.join(work, "supply.csv")
    ts, vs = write_supply(supply_file, supply, V_rms, duration)
    sim_file = os.path.join(work, "sim.csv")
    subprocess.run([maglev, "simulate", "--model", model, "--supply-trace", supply_file,
                    "--duration", fmt(duration), "--rate", fmt(rate), "--out", sim_file],
                   check=True, stdout=subprocess.DEVNULL)
    sim = read_csv(sim_file)

    n = int(round(duration * rate))
    t = np.arange(n + 1) / rate
    if len(sim["t"]) != n + 1 or np.max(np.abs(sim["t"] - t)) > 1e-12:
        sys.exit("generate_lab_traces: maglev simulate's rows are not k / %g s" % rate)
    step = int(round(supply["rate"] / rate))  # supply samples per row
    if abs(step * rate - supply["rate"]) > 1e-9 * supply["rate"]:
        sys.exit("generate_lab_traces: supply.rate must be a multiple of sampling.rate")
    v_true = vs[::step][: n + 1]

    # One Generator per trace; every draw is made for every row whatever --without says.
    rng = np.random.default_rng(spec["seed"])
    w_v = rng.standard_normal(n + 1)
    w_i1 = rng.standard_normal(n + 1)
    w_ar = rng.standard_normal(n + 1)
    w_z = rng.standard_normal(n + 1)

    v = v_true + noise["v_sd"] * w_v
    if "coloured" in without:
        total = math.hypot(noise["i1_white_sd"], noise["i1_ar_sd"])
        i1 = sim["i1"] + total * w_i1
    else:
        a = math.exp(-1.0 / noise["i1_ar_tau"])
        i1 = sim["i1"] + noise["i1_white_sd"] * w_i1 + ar1(w_ar, a, noise["i1_ar_sd"])

    # Camera frames: the row nearest each frame time k / z_rate.
    frames = sorted({int(round(k / z_rate * rate)) for k in range(int(math.floor(duration * z_rate + 1e-9)) + 1)})
    delay = 0.0 if "latency" in without else camera["z_delay"]
    offset = 0.0 if "offset" in without else camera["z_offset"]
    rows = np.array(frames)
    z_frames = delayed(t, sim["z"], sim["zdot"], t[rows] - delay) + offset + noise["z_sd"] * w_z[rows]
    z_cells = [""] * (n + 1)
    for r, zk in zip(frames, z_frames):
        z_cells[r] = fmt(zk)

    path = os.path.join(out_dir, spec["file"])
    effects = ", ".join(e for e in EFFECTS if e not in without) or "none"
    with open(path, "w") as f:
        f.write("# lab-like synthetic trace (not measured), generate_lab_traces.py: V_rms %s V "
                "(fundamental), seed %d, truth %s + truth_lab_sensors.toml%s\n"
                % (fmt(V_rms), spec["seed"], os.path.basename(model),
                   "" if not without else ", without " + ",".join(sorted(without))))
        f.write("# richer than the fitted model: %s; empty z cell = no camera frame\n" % effects)
        f.write("t,v,i1,z\n")
        for k in range(n + 1):
            f.write(fmt(t[k]) + "," + fmt(v[k]) + "," + fmt(i1[k]) + "," + z_cells[k] + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("maglev", nargs="?", default=os.path.join(HERE, "..", "..", "..", "build", "cli", "maglev"))
    ap.add_argument("--out-dir", default=HERE)
    ap.add_argument("--without", default="", help="comma-separated effects to leave out: " + ",".join(EFFECTS))
    args = ap.parse_args()
    without = {e for e in args.without.split(",") if e}
    if without - set(EFFECTS):
        sys.exit("generate_lab_traces: unknown effect(s) %s (known: %s)" % (",".join(sorted(without - set(EFFECTS))),
                                                                          ",".join(EFFECTS)))
    if not os.access(args.maglev, os.X_OK):
        sys.exit("generate_lab_traces: no maglev binary at %s (build it, or give its path)" % args.maglev)
    with open(os.path.join(HERE, "truth_lab_sensors.toml"), "rb") as f:
        cfg = tomllib.load(f)
    os.makedirs(args.out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        for spec in cfg["trace"]:
            print(make_trace(os.path.abspath(args.maglev), spec, cfg, without, args.out_dir, work))


if __name__ == "__main__":
    main()
