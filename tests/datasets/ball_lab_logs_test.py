#!/usr/bin/python3
"""The lab-like ball-levitator logs of datasets/ball_levitator/lab_logs (generate_lab_logs.py):
  1. the committed generator reproduces the committed logs bit for bit over their first
     seconds (the simulation is causal and its noise is drawn for the whole log first, so a
     prefix is the log's own; the whole logs take ~15 s and are left to the generator);
  2. the logs hold what the README says: rows, rate, columns, the ball on its post before the
     loop engages, the drive saturated at lift-off, the converters' levels, the coil's equation
     in the logged u and i (R recovered: u's timing convention), the probe;
  3. the generator's plant agrees with `maglev simulate` where the two models overlap: the
     single loop of a ball_levitator model file (voltage source, no converters, no noise), once
     with linear iron and once with everything both have (saturation, eddy lag, x0, amplifier
     lag, sensor delay).
Usage: ball_lab_logs_test.py MAGLEV"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
LOGS = os.path.join(ROOT, "datasets", "ball_levitator", "lab_logs")
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, LOGS)
import generate_lab_logs as gen  # noqa: E402  (the generator, for its log table and single loop)

PREFIX = 5.0  # [s] reproduced: the rest on the post, the lift-off and the probes' first seconds
failures = []
passed = 0


def check(ok, what):
    global passed
    print(("ok    " if ok else "FAIL  ") + what)
    if ok:
        passed += 1
    else:
        failures.append(what)


def data_lines(path):
    with open(path) as f:
        return [ln for ln in f if not ln.startswith("#")]


def columns(path):
    lines = data_lines(path)
    names = lines[0].strip().split(",")
    data = np.array([[float(c) for c in ln.split(",")] for ln in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def on_grid(values, spec, printed):
    """Every value within the print rounding of a level low + c q of a b-bit converter."""
    bits, low, high = spec
    q = (high - low) / 2 ** bits
    c = np.round((values - low) / q)
    return bool(np.all(np.abs(values - (low + c * q)) <= 0.5 * 10.0 ** -printed + 1e-12))


def reproduction():
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([sys.executable, os.path.join(LOGS, "generate_lab_logs.py"), "--out-dir", work,
                        "--until", str(PREFIX)], check=True, stderr=subprocess.DEVNULL)
        for log in gen.LOGS:
            fresh = open(os.path.join(work, log["file"])).read().splitlines()
            committed = open(os.path.join(LOGS, log["file"])).read().splitlines()[:len(fresh)]
            same = fresh == committed
            where = next((k for k, (a, b) in enumerate(zip(fresh, committed)) if a != b), None)
            check(same, "%s: the first %d lines (t <= %g s) regenerated bit for bit%s" %
                  (log["file"], len(fresh), PREFIX, "" if same else " (first difference at line %s)" % where))


def contents():
    for log in gen.LOGS:
        path = os.path.join(LOGS, log["file"])
        size = os.path.getsize(path)
        check(size <= 3e6, "%s: %.2f MB (at most 3 MB)" % (log["file"], size / 1e6))
        c = columns(path)
        t = c["t"]
        rows = int(round(log["duration"] * 1000)) + 1
        check(list(c) == ["t", "r", "y", "u", "i"] and t.size == rows and t[0] == 0.0 and
              np.allclose(np.diff(t), 1e-3, atol=1e-9),
              "%s: columns t,r,y,u,i, %d rows at 1 kHz (README: %g s)" % (log["file"], t.size, log["duration"]))
        # Converters (README): y 12 bit on 0..5 V, i 12 bit on +-5 A, u 12 bit on +-25 V,
        # printed with 6, 5 and 4 decimals.
        check(on_grid(c["y"], (12, 0.0, 5.0), 6) and on_grid(c["i"], (12, -5.0, 5.0), 5) and
              on_grid(c["u"], (12, -25.0, 25.0), 4), "%s: y, i, u on their 12-bit converters' levels" % log["file"])
        # Before the loop engages the ball rests on its post: y at the post's reading (sensor
        # at 14 mm: 0.03 + 332.5 x - 475 x^2 = 4.5924 V) within 4 sd of its 2 mV noise plus a
        # level, and no current (within 4 sd of its 3 mA noise plus a level); after the
        # lift-off it levitates near 6 mm (README: y about 2.03 V).
        rest = t < log["t_on"] - 0.01
        post = 0.03 + 332.5 * 0.014 - 475.0 * 0.014 ** 2
        check(np.all(np.abs(c["y"][rest] - post) < 4 * 2e-3 + 5.0 / 4096) and
              np.all(np.abs(c["i"][rest]) < 4 * 3e-3 + 10.0 / 4096),
              "%s: on its post for t < %g s (y %.4f..%.4f V, |i| <= %.4f A)" %
              (log["file"], log["t_on"], c["y"][rest].min(), c["y"][rest].max(), np.abs(c["i"][rest]).max()))
        lift = (t >= log["t_on"]) & (t < log["t_on"] + 0.5)
        saturated = int(np.sum(c["u"][lift] > 23.9))
        check(saturated >= 10, "%s: the drive saturated at lift-off (%d rows of u > 23.9 V in its first 0.5 s)" %
              (log["file"], saturated))
        held = (t > log["t_on"] + 1.5) & (t < log["t_on"] + 2.5)
        check(abs(np.mean(c["y"][held]) - (0.03 + 332.5 * 0.006 - 475 * 0.006 ** 2)) < 0.05,
              "%s: levitating near 6 mm after the lift-off (mean y %.4f V)" % (log["file"], np.mean(c["y"][held])))
        if log["t_off"] is not None:
            late = t > log["t_off"] + 0.2
            check(np.all(np.abs(c["y"][late] - post) < 4 * 2e-3 + 5.0 / 4096),
                  "%s: back on its post after the loop stops at %g s" % (log["file"], log["t_off"]))
        # The coil's equation in the logged u and i (README: u is the mean coil voltage over
        # [t_k, t_k + 1 ms)): over 20 ms blocks of the levitation, sum(u) Ts = R int(i) dt
        # + L_eff (i_end - i_start) + the motional and eddy terms (millivolts against R i = 7 V).
        # Least squares recovers R = 11.6 Ohm (README) to its sd of 0.3 %; 0.5 %. The current's
        # noise biases L_eff (errors in variables), so only R is held.
        B = 20
        k0 = np.arange(int((log["t_on"] + 2.0) * 1000), int(((log["t_off"] or log["duration"]) - 0.5) * 1000) - B, B)
        U = np.array([c["u"][k:k + B].sum() * 1e-3 for k in k0])
        I = np.array([(c["i"][k:k + B + 1].sum() - 0.5 * (c["i"][k] + c["i"][k + B])) * 1e-3 for k in k0])
        dI = np.array([c["i"][k + B] - c["i"][k] for k in k0])
        (R, L), *_ = np.linalg.lstsq(np.c_[I, dI], U, rcond=None)
        check(abs(R / 11.6 - 1) < 0.005, "%s: the coil's equation in u and i gives R = %.4f Ohm (truth 11.6), L_eff %.3f H" %
              (log["file"], R, L))
        # The probe, from the README's formula computed here: a multisine shows as lines at its
        # frequencies (u's DFT over whole periods of the probe window, each line above 5x the
        # median of the bins between the lines); a reference probe is r minus the set points.
        p = log["probe"]
        win = (t >= p["start"] + 1.0) & (t < p["stop"] - 1.0)
        if p["into"] == "reference":
            base = np.array([gen.setpoint(dict(log, probe=None), tt) for tt in t[win]])
            s = t[win] - p["start"]
            probe = sum(p["amplitude"] * np.sin(2 * math.pi * p["f_min"] * (p["f_max"] / p["f_min"]) **
                                                ((j - 1) / (p["count"] - 1)) * s - math.pi * j * (j - 1) / p["count"])
                        for j in range(1, p["count"] + 1))
            err = np.max(np.abs(c["r"][win] - base - probe))
            check(err < 1e-7, "%s: r = set points + the %d-line multisine of %g m (max difference %.1e m)" %
                  (log["file"], p["count"], p["amplitude"], err))
        elif p["kind"] == "multisine":
            # Lock-in (Hann window) at each line and midway (geometric) between neighbours.
            tw = t[win]
            hann = np.hanning(tw.size)
            u = c["u"][win] - np.mean(c["u"][win])

            def amplitude(f):
                return abs(np.sum(hann * u * np.exp(-2j * math.pi * f * tw))) * 2 / np.sum(hann)
            lines = [p["f_min"] * (p["f_max"] / p["f_min"]) ** ((j - 1) / (p["count"] - 1)) for j in range(1, p["count"] + 1)]
            between = np.median([amplitude(math.sqrt(a * b)) for a, b in zip(lines, lines[1:])])
            ratio = min(amplitude(f) for f in lines) / between
            check(ratio > 5, "%s: the %d probe lines in u, the weakest %.0fx the median amplitude between lines" %
                  (log["file"], p["count"], ratio))
        else:
            # The chirp in u, where the inner current loop lets it through (f > 10 Hz: below,
            # the PI cancels a drive disturbance): its correlation with the chirp's sine and
            # cosine (the loop shifts its phase), against 1/sqrt(N) for no probe.
            T = p["stop"] - p["start"]
            k = math.log(p["f_max"] / p["f_min"])
            win &= t >= p["start"] + T * math.log(10.0 / p["f_min"]) / k
            phase = 2 * math.pi * p["f_min"] * T / k * (np.exp(k * (t[win] - p["start"]) / T) - 1)
            u = c["u"][win] - np.mean(c["u"][win])
            rho = math.hypot(np.dot(u, np.sin(phase)), np.dot(u, np.cos(phase))) / math.sqrt(np.dot(u, u) * u.size / 2)
            check(rho > 10 / math.sqrt(u.size), "%s: u holds the chirp 10..%g Hz: correlation %.3f (no probe: %.3f)" %
                  (log["file"], p["f_max"], rho, 1 / math.sqrt(u.size)))


# The shared parameter set: the Quanser plant with a small coil inductance, so that a position
# PID on a voltage source is stable at 1 kHz (gains near those maglev design found for it).
BASE = {
    "plant": {"R": 11.0, "L_inf": 0.03, "k_F": 6.5308e-5, "x0": 0.0, "m": 0.068, "gravity": 9.81, "gap_max": 0.014},
    "amplifier": {"kind": "voltage", "K_a": 2.4, "tau_a": 0.0, "limit": 24.0},
    "sensor": {"gain": 339.2857142857143, "offset": 0.0, "delay": 0.0},
    "controller": {"Ts": 0.001, "Kp": 700.0, "Ki": 3000.0, "Kd": 10.0, "Tf": 0.001, "u_ff": 2.8,
                   "calibration_gain": 339.2857142857143, "calibration_offset": 0.0, "u_min": 0.0, "u_max": 8.0,
                   "delay_samples": 1},
    "experiment": {"r0": 0.006, "step_times": [0.1], "step_levels": [0.0063], "multisine_amplitude": 2e-5,
                   "multisine_count": 4, "multisine_f_min": 2.0, "multisine_f_max": 30.0, "duration": 0.4},
}


def toml(model):
    out = ['system = "ball_levitator"']
    for section, keys in model.items():
        out.append("[%s]" % section)
        for k, v in keys.items():
            out.append("%s = %s" % (k, ('"%s"' % v) if isinstance(v, str) else repr(v)))
    return "\n".join(out) + "\n"


def agreement(maglev):
    rich = {k: dict(v) for k, v in BASE.items()}
    rich["plant"].update({"x0": 5e-4, "tau_e": 1.5e-3, "i_sat": 2.0})
    rich["amplifier"]["tau_a"] = 1e-4
    rich["sensor"].update({"delay": 2.5e-4, "offset": 0.03, "gain": 332.5})
    rich["controller"]["u_ff"] = 3.0
    for name, model in (("linear iron", BASE), ("x0, saturation, eddy lag, amplifier lag, sensor delay", rich)):
        with tempfile.TemporaryDirectory() as work:
            path = os.path.join(work, "model.toml")
            open(path, "w").write(toml(model))
            out = os.path.join(work, "sim.csv")
            subprocess.run([maglev, "simulate", "--model", path, "--rtol", "1e-12", "--atol", "1e-14",
                            "--channels", "r,y,u,i,x", "--out", out], check=True, stdout=subprocess.DEVNULL)
            m = columns(out)
        g = np.array(gen.simulate_single_loop(model, model["experiment"]["duration"], 100))
        n = min(len(g), m["t"].size)
        # Tolerance 1e-8 of each channel's range: the generator's RK4 at Ts/100 is within its
        # own run at Ts/50 (printed; RK4's error falls 16-fold per halving, so that difference
        # bounds the error at Ts/100 too), maglev at rtol 1e-12 closer still.
        g2 = np.array(gen.simulate_single_loop(model, model["experiment"]["duration"], 50))
        worst, own = {}, {}
        for col, name_ in enumerate(["t", "r", "y", "u", "i", "x"]):
            span = np.ptp(m[name_][:n]) or 1.0
            worst[name_] = np.max(np.abs(g[:n, col] - m[name_][:n])) / span
            own[name_] = np.max(np.abs(g[:n, col] - g2[:n, col])) / span
        ok = all(v < 1e-8 for v in worst.values())
        check(ok, "%s: generator vs maglev simulate over %.1f s, max |difference| / range: %s (RK4 Ts/100 vs Ts/50: %s)" %
              (name, model["experiment"]["duration"], ", ".join("%s %.1e" % kv for kv in worst.items() if kv[0] != "t"),
               ", ".join("%s %.1e" % kv for kv in own.items() if kv[0] != "t")))


def main():
    maglev = os.path.abspath(sys.argv[1])
    reproduction()
    contents()
    agreement(maglev)
    print("%d passed, %d failed" % (passed, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
