#!/usr/bin/python3
"""The lab-like ring traces of datasets/thomson_ring/traces (generate_lab_traces.py):
  1. the committed generator, with the built maglev, reproduces the committed traces;
  2. their v column is the supply of truth_lab_sensors.toml plus white noise of its sd,
     recomputed here from the TOML (not by the generator's code);
  3. `maglev identify` as in reports/baselines/pipelines.sh, with z.offset free, recovers the
     camera offset and flags the coloured i1 noise as misfit, with the 4th-difference noise
     estimate that AR(1) + white noise predicts.
Usage: lab_traces_test.py MAGLEV"""
import json
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TRACES = os.path.join(ROOT, "datasets", "thomson_ring", "traces")
failures = []
passed = 0


def check(ok, what):
    global passed
    print(("ok    " if ok else "FAIL  ") + what)
    if ok:
        passed += 1
    else:
        failures.append(what)


def read(path):
    """Columns by name; an empty cell becomes NaN."""
    with open(path) as f:
        lines = [ln.rstrip("\n") for ln in f if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(c) if c else np.nan for c in ln.split(",")] for ln in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def main():
    maglev = os.path.abspath(sys.argv[1])
    with open(os.path.join(TRACES, "truth_lab_sensors.toml"), "rb") as f:
        cfg = tomllib.load(f)

    # 1. Reproduction. Bit-identical on the build that wrote them; elsewhere the simulated part
    # may move by rounding (CVODES at rtol 1e-8 on another compiler): 1e-9 of each column's
    # range is 1e4 times below its noise and far above rounding.
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([sys.executable, os.path.join(TRACES, "generate_lab_traces.py"), maglev, "--out-dir", work],
                       check=True, stdout=subprocess.DEVNULL)
        for spec in cfg["trace"]:
            name = spec["file"]
            committed = open(os.path.join(TRACES, name), "rb").read()
            fresh = open(os.path.join(work, name), "rb").read()
            if committed == fresh:
                check(True, "%s: regenerated bit for bit" % name)
                continue
            a, b = read(os.path.join(TRACES, name)), read(os.path.join(work, name))
            same_cells = all(np.array_equal(np.isnan(a[c]), np.isnan(b[c])) for c in a) and a.keys() == b.keys()
            worst = max(np.nanmax(np.abs(a[c] - b[c])) / np.nanmax(np.abs(a[c])) for c in a) if same_cells else math.inf
            check(worst <= 1e-9, "%s: regenerated within %.1e of each column's range (limit 1e-9)" % (name, worst))

    # 2. v = supply + white noise. Over N rows, the sample sd of white noise with sd s lies
    # within s (1 +- 4 / sqrt(2 N)) with probability 1 - 6e-5; its mean within 4 s / sqrt(N).
    s = cfg["supply"]
    for spec in cfg["trace"]:
        tr = read(os.path.join(TRACES, spec["file"]))
        w = 2 * math.pi * s["f"] * tr["t"]
        supply = math.sqrt(2) * spec["V_rms"] * (np.cos(w) + s["h3"] * np.cos(3 * w + s["phi3"]) +
                                                 s["h5"] * np.cos(5 * w + s["phi5"]))
        e = tr["v"] - supply
        n, sd = e.size, cfg["noise"]["v_sd"]
        check(abs(e.std() / sd - 1) < 4 / math.sqrt(2 * n) and abs(e.mean()) < 4 * sd / math.sqrt(n),
              "%s: v - supply has mean %.4f V, sd %.4f V (truth 0, %g V)" % (spec["file"], e.mean(), e.std(), sd))
        frames = int(np.sum(~np.isnan(tr["z"])))
        expected = int(math.floor(spec["duration"] * cfg["sampling"]["z_rate"] + 1e-9)) + 1
        check(frames == expected, "%s: %d camera frames (k / z_rate in the duration: %d)" % (spec["file"], frames, expected))

    # 3. Identification from Table 1 as in reports/baselines/pipelines.sh, plus z.offset.
    ring = os.path.join(ROOT, "datasets", "thomson_ring")
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "identify.json")
        subprocess.run([maglev, "identify", "--model", os.path.join(ring, "maximov2020.toml"),
                        "--trace", os.path.join(TRACES, "switch_on_120V.csv"),
                        "--trace", os.path.join(TRACES, "switch_on_170V.csv"),
                        "--free", "R1,l1,R2,beta,alpha1,alpha2,beta1,beta2,z.offset", "--json", out],
                       check=True, stdout=subprocess.DEVNULL)
        r = json.load(open(out))
    off = r["parameters"]["z.offset"]
    truth = cfg["camera"]["z_offset"]
    check(abs(off["value"] - truth) <= 3 * off["std_error"],
          "z.offset %.5f +- %.5f m recovers the camera's %.4f m within 3 sigma" % (off["value"], off["std_error"], truth))
    # The 4th-difference estimate sigma^2 = var(d)/70 (docs/identification.md) of white noise
    # (sd w) plus AR(1) noise (sd c, coefficient a): var(d) = 70 w^2 + c^2 sum_ij k_i k_j a^|i-j|,
    # k = (1, -4, 6, -4, 1), i.e. c^2 (70 + 2 (-56 a + 28 a^2 - 8 a^3 + a^4)). It sees only the
    # white part and a little of the AR part, so rms / sigma exceeds 1 and i1 must be a misfit.
    nz = cfg["noise"]
    a = math.exp(-1 / nz["i1_ar_tau"])
    k = np.array([1.0, -4.0, 6.0, -4.0, 1.0])
    lag = np.abs(np.subtract.outer(np.arange(5), np.arange(5)))
    predicted = math.sqrt(nz["i1_white_sd"] ** 2 + nz["i1_ar_sd"] ** 2 * float(k @ (a ** lag) @ k) / 70.0)
    for c in r["statistics"]["channels"]:
        if c["channel"] != "i1":
            continue
        name = os.path.basename(c["source"])
        # sd of sigma-hat over 12 501 samples: ~1 % (var(sigma^2-hat / sigma^2) ~ 5.26 / N); 5 % bound.
        check(abs(c["sigma"] / predicted - 1) < 0.05,
              "%s i1: estimated noise %.5f A (AR(1) + white predicts %.5f A)" % (name, c["sigma"], predicted))
        check(c["goodness"]["misfit"] and c["goodness"]["whiteness_p"] < 1e-3,
              "%s i1: misfit raised, whiteness p = %.3g (coloured noise)" % (name, c["goodness"]["whiteness_p"]))
    print("%d passed, %d failed" % (passed, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
