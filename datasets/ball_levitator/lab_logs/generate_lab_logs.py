#!/usr/bin/python3
"""Lab-like logs of an electromagnet-ball levitator (synthetic, not measured): README.md here.

An independent implementation of the physics (it shares no code with maglev, which the logs
test): the continuous plant integrated by classical Runge-Kutta 4 at fixed steps, the digital
controllers at their own rates between those steps, the converters, the noise and the logger.

  generate_lab_logs.py [--out-dir DIR] [--only FILE,...] [--until T] [--without EFFECT,...]
                       [--substeps N]

  --until T      write only the rows with t <= T (the test reproduces the logs' first seconds:
                 the simulation is causal and the noise is drawn for the whole log first)
  --without      leave effects out, with the same noise draws: saturation, eddy, force_law,
                 curvature, delay, quantisation, noise (for studies and the integrator check)
  --substeps N   Runge-Kutta steps per inner-loop period (default 4, h = 50 us; README: accuracy)

Deterministic: numpy's PCG64 seeded per log, floats written with fixed formats; two runs give
identical bytes. Debian's /usr/bin/python3 with numpy.
"""
import argparse
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------------------------
# The truth (SI units). README.md, "The truth", lists the same values with their sources.
PLANT = {
    "m": 0.068,          # ball mass [kg]
    "g0": 9.81,          # gravity [m/s^2]
    "R": 11.6,           # coil + sense resistor, warm [Ohm]
    "L_inf": 0.40,       # coil inductance with the ball far away [H]
    "k_F": 6.5308e-5,    # force constant at the reference distance [N m^2/A^2]
    "x0": 0.0,           # distance offset of the magnetic circuit [m]
    "n": 2.25,           # force-law exponent: F ~ 1/D^n (the fitted model has n = 2)
    "D_ref": 0.006,      # distance where the force law meets k_F g(i)/D^2 [m]
    "i_sat": 2.0,        # saturation current of the iron [A]
    "tau_e": 1.5e-3,     # eddy-current lag of the magnetising current [s]
    "x_post": 0.014,     # the post the ball rests on [m] (gap from the magnet's face)
}
AMPLIFIER = {"K": 2.4, "tau": 1.0e-4, "limit": 24.0}  # V/V, s, V (linear power amplifier)
SENSOR = {                                             # optical gap sensor, y = f(x(t - delay))
    "gain": 332.5,        # [V/m] at the magnet's face
    "offset": 0.03,       # [V]
    "curvature": -475.0,  # [V/m^2]: the local gain falls 4 % over the 14 mm travel
    "delay": 2.5e-4,      # [s]
    "noise": 2.0e-3,      # [V] white, before the controller's ADC (the loop acts on it)
}
CURRENT_NOISE = 3.0e-3    # [A] white, on the current sensor before the inner loop's ADC
VOLTAGE_NOISE = 1.0e-2    # [V] white, on the logged coil voltage (monitoring only)
# 12-bit converters: (bits, low, high) of the input range; a code c stands for low + c q.
ADC_Y = (12, 0.0, 5.0)      # position reading [V]
ADC_I = (12, -5.0, 5.0)     # current reading [A] (Hall sensor, 1 V/A into +-5 V)
DAC_V = (12, -10.0, 10.0)   # voltage command to the amplifier [V]
ADC_U = (12, -25.0, 25.0)   # coil voltage, integrating (sigma-delta) over each log period [V]

# The cascaded controller (firmware; NOT given to the fit). Inner: current PI at 5 kHz with the
# resistive feedforward; outer: position PID at 1 kHz producing the current reference.
INNER = {"Ts": 2.0e-4, "Kp": 300.0, "Ki": 9.0e3, "R_ff": 11.0}  # s, V/A, V/(A s), Ohm
OUTER = {"Ts": 1.0e-3, "Kp": 375.0, "Ki": 3500.0, "Kd": 4.0, "Tf": 2.5e-3,  # s, A/m, A/(m s), A s/m, s
         "i_ff": 0.6, "i_max": 3.0,                                        # A
         "cal_gain": 4.75 / 0.014, "cal_offset": 0.0}                      # the firmware's calibration [V/m], [V]
# The firmware's trajectory: the lift-off ramps r from 13 mm to the first set point, each later set
# point is reached by a ramp of its own (raised cosine).
RAMP = {"from": 0.013, "lift": 1.0, "step": 0.5}  # m, s, s

# The logs: lift-off from the post at t_on, then the set points and a probe (README.md).
LOGS = [
    {"file": "lab_multisine.csv", "seed": 1, "duration": 40.0, "t_on": 1.0, "t_off": None,
     "setpoints": [(0.0, 0.006)],
     "probe": {"into": "current", "kind": "multisine", "amplitude": 0.008, "count": 24,
               "f_min": 0.5, "f_max": 60.0, "start": 4.0, "stop": 39.5}},
    {"file": "lab_chirp.csv", "seed": 2, "duration": 40.0, "t_on": 0.8, "t_off": 38.0,
     "setpoints": [(0.0, 0.006), (14.0, 0.0055), (24.0, 0.0065), (32.0, 0.006)],
     "probe": {"into": "drive", "kind": "chirp", "amplitude": 1.5, "f_min": 1.0, "f_max": 100.0,
               "start": 3.0, "stop": 37.0}},
    {"file": "lab_held_out.csv", "seed": 3, "duration": 30.0, "t_on": 1.2, "t_off": None,
     "setpoints": [(0.0, 0.006), (10.0, 0.0065), (20.0, 0.0055)],
     "probe": {"into": "reference", "kind": "multisine", "amplitude": 2.0e-5, "count": 12,
               "f_min": 0.3, "f_max": 15.0, "start": 3.0, "stop": 29.5}},
]
EFFECTS = ("saturation", "eddy", "force_law", "curvature", "delay", "quantisation", "noise")
TAPER = 0.5  # [s] raised-cosine fade of a probe in and out


# ---------------------------------------------------------------------------------------------
# Signals.
def multisine(t, amplitude, count, f_min, f_max):
    """Sum of `count` sines, log-spaced f_min..f_max, Schroeder phases -pi j (j - 1) / count."""
    total = 0.0
    for j in range(1, count + 1):
        f = f_min if count == 1 else f_min * (f_max / f_min) ** ((j - 1.0) / (count - 1.0))
        total += amplitude * math.sin(2.0 * math.pi * f * t - math.pi * j * (j - 1.0) / count)
    return total


def probe_value(p, t):
    """The probe at time t (0 outside [start, stop]), faded in and out over TAPER."""
    if p is None or t < p["start"] or t > p["stop"]:
        return 0.0
    s = t - p["start"]
    fade = min(1.0, s / TAPER, (p["stop"] - t) / TAPER)
    fade = 0.5 - 0.5 * math.cos(math.pi * fade)
    if p["kind"] == "multisine":
        return fade * multisine(s, p["amplitude"], p["count"], p["f_min"], p["f_max"])
    # Logarithmic chirp: f(s) = f_min (f_max / f_min)^(s / T), phase = 2 pi int_0^s f.
    T = p["stop"] - p["start"]
    k = math.log(p["f_max"] / p["f_min"])
    phase = 2.0 * math.pi * p["f_min"] * T / k * (math.exp(k * s / T) - 1.0)
    return fade * p["amplitude"] * math.sin(phase)


def ramp(s):
    """0 before s = 0, 1 after s = 1, a raised cosine between."""
    return 0.5 - 0.5 * math.cos(math.pi * min(max(s, 0.0), 1.0))


def setpoint(log, t):
    """The position reference: the lift-off ramp from RAMP["from"] at t_on, then a ramp to each
    later set point from its time on."""
    points = log["setpoints"]
    r = RAMP["from"] + ramp((t - log["t_on"]) / RAMP["lift"]) * (points[0][1] - RAMP["from"])
    for (_, before), (time, level) in zip(points, points[1:]):
        r += ramp((t - time) / RAMP["step"]) * (level - before)
    if log["probe"] and log["probe"]["into"] == "reference":
        r += probe_value(log["probe"], t)
    return r


def convert(v, spec, on=True):
    """A b-bit converter over [low, high): the nearest code, clamped to 0 .. 2^b - 1."""
    bits, low, high = spec
    q = (high - low) / 2 ** bits
    if not on:
        return min(max(v, low), low + (2 ** bits - 1) * q)
    code = math.floor((v - low) / q + 0.5)
    return low + min(max(code, 0), 2 ** bits - 1) * q


# ---------------------------------------------------------------------------------------------
# The continuous plant: s = (x, xdot, i, i_m, Q), Q = the integral of the coil voltage (for the
# integrating ADC). The amplifier's output a(t) = c + (a_0 - c) exp(-(t - t_0)/tau) is exact
# between commands; the coil sees v = clamp(a, +-limit). Derivation: README.md, "The model".
class Plant:
    def __init__(self, plant, amplifier, sensor, without=()):
        self.p = dict(plant)
        if "force_law" in without:
            self.p["n"] = 2.0
        if "saturation" in without:
            self.p["i_sat"] = None
        if "eddy" in without:
            self.p["tau_e"] = 0.0
        self.amp = dict(amplifier)
        self.sensor = dict(sensor)
        if "curvature" in without:
            self.sensor["curvature"] = 0.0
        if "delay" in without:
            self.sensor["delay"] = 0.0
        self._f = self.derivative()

    def magnetic(self, i):
        """g(i), g'(i), g''(i): i^2, or i_sat^2 ln(1 + i^2/i_sat^2) for saturating iron."""
        i_sat = self.p["i_sat"]
        if not i_sat:
            return i * i, 2.0 * i, 2.0
        q = i * i / (i_sat * i_sat)
        d = 1.0 + q
        return i_sat * i_sat * math.log(d), 2.0 * i / d, 2.0 * (1.0 - q) / (d * d)

    def shape(self, x):
        """phi(D) and phi'(D) of the co-energy term k_F g(i_m) phi(D), D = x + x0:
        phi = D_ref^(n-2) D^(1-n) / (n - 1), so -phi' = D_ref^(n-2) / D^n (1/D, 1/D^2 at n = 2)."""
        p = self.p
        D = max(x + p["x0"], 1e-6)
        n = p["n"]
        c = p["D_ref"] ** (n - 2.0)
        return c * D ** (1.0 - n) / (n - 1.0), -c * D ** (-n)

    def force(self, i_m, x):
        """The magnetic force on the ball towards the magnet [N]."""
        g, _, _ = self.magnetic(i_m)
        _, dphi = self.shape(x)
        return -self.p["k_F"] * g * dphi

    def derivative(self):
        """The right-hand side f(t, x, xdot, i, i_m, hold) -> (xdot, xddot, di/dt, di_m/dt, v) as a
        closure over the parameters (the integrator's inner loop; the same arithmetic as the
        methods above)."""
        p = self.p
        i_sat = p["i_sat"]
        m, g0, R, L, kF, x0, n = p["m"], p["g0"], p["R"], p["L_inf"], p["k_F"], p["x0"], p["n"]
        tau_e, x_post = p["tau_e"], p["x_post"]
        eddy = tau_e > 0.0
        c = p["D_ref"] ** (n - 2.0)
        tau, lim = self.amp["tau"], self.amp["limit"]
        exp, log = math.exp, math.log

        def f(t, x, v, i, im, hold):
            a_c, a_0, t_0 = hold
            a = a_c + (a_0 - a_c) * exp(-(t - t_0) / tau) if tau > 0.0 else a_c
            vc = min(max(a, -lim), lim)
            if not eddy:
                im = i
            if i_sat:  # magnetic(im), inlined
                qs = im * im / (i_sat * i_sat)
                d = 1.0 + qs
                g, g1, g2 = i_sat * i_sat * log(d), 2.0 * im / d, 2.0 * (1.0 - qs) / (d * d)
            else:
                g, g1, g2 = im * im, 2.0 * im, 2.0
            D = max(x + x0, 1e-6)
            phi, dphi = c * D ** (1.0 - n) / (n - 1.0), -c * D ** (-n)
            acc = g0 + kF * g * dphi / m       # m xddot = m g0 - F, F = -k_F g phi'
            dx = v
            if x >= x_post and v >= 0.0 and acc >= 0.0:
                dx, acc = 0.0, 0.0             # resting on the post
            emf = vc - R * i - kF * g1 * dphi * v   # v - R i - (d lambda/dx) xdot   (L2)
            if eddy:
                dim = (i - im) / tau_e
                di = (emf - kF * g2 * phi * dim) / L
            else:
                di = dim = emf / (L + kF * g2 * phi)
            return dx, acc, di, dim, vc
        return f

    def advance(self, s, t0, t1, hold, steps):
        """RK4 from t0 to t1 in `steps` equal steps; the post stops the ball (inelastic)."""
        h = (t1 - t0) / steps
        t = t0
        f = self._f
        x_post = self.p["x_post"]
        x, v, i, im, q = s
        isfinite = math.isfinite
        for _ in range(steps):
            hh = 0.5 * h
            a1, b1, c1, d1, e1 = f(t, x, v, i, im, hold)
            a2, b2, c2, d2, e2 = f(t + hh, x + hh * a1, v + hh * b1, i + hh * c1, im + hh * d1, hold)
            a3, b3, c3, d3, e3 = f(t + hh, x + hh * a2, v + hh * b2, i + hh * c2, im + hh * d2, hold)
            a4, b4, c4, d4, e4 = f(t + h, x + h * a3, v + h * b3, i + h * c3, im + h * d3, hold)
            w = h / 6.0
            x = x + w * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            v = v + w * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
            i = i + w * (c1 + 2.0 * c2 + 2.0 * c3 + c4)
            im = im + w * (d1 + 2.0 * d2 + 2.0 * d3 + d4)
            q = q + w * (e1 + 2.0 * e2 + 2.0 * e3 + e4)
            t += h
            if x > x_post:
                x, v = x_post, 0.0
            if not (x > 0.0) or not (isfinite(v) and isfinite(i) and isfinite(im) and isfinite(q)):
                raise RuntimeError("the ball reached the magnet's face (or the state diverged) at t = %.6f s" % t)
        return [x, v, i, im, q]

    def amplifier_at(self, t, hold):
        """The amplifier's state a(t) (before its limit)."""
        a_c, a_0, t_0 = hold
        tau = self.amp["tau"]
        return a_c + (a_0 - a_c) * math.exp(-(t - t_0) / tau) if tau > 0.0 else a_c

    def reading(self, x):
        """The sensor's output for the gap x (before noise and ADC)."""
        c = self.sensor
        return c["offset"] + c["gain"] * x + c["curvature"] * x * x


def integrate(plant, s, t0, t1, hold, h_max, events=()):
    """The plant from t0 to t1 with at most h_max per RK4 step, stopping at each event time in
    (t0, t1) to call events' callback with the state there. Returns the state at t1."""
    cuts = sorted(e for e in events if t0 < e[0] < t1)
    t = t0
    for te, callback in cuts + [(t1, None)]:
        steps = max(1, int(math.ceil((te - t) / h_max - 1e-9)))
        s = plant.advance(s, t, te, hold, steps)
        t = te
        if callback:
            callback(s)
    return s


# ---------------------------------------------------------------------------------------------
# The lab's loop: the cascade, the logger.
def simulate_log(log, without=(), substeps=4, until=None):
    """The rows (t, r, y, u, i) of `log` up to `until` (default: its duration)."""
    plant = Plant(PLANT, AMPLIFIER, SENSOR, without)
    quantise = "quantisation" not in without
    noisy = "noise" not in without
    To, Ti = OUTER["Ts"], INNER["Ts"]
    M = int(round(To / Ti))
    rows = int(math.floor(log["duration"] / To + 1e-9)) + 1
    last = rows if until is None else min(rows, int(math.floor(until / To + 1e-9)) + 1)
    # The noise of the whole log first, in this order: sensor, current, coil voltage.
    rng = np.random.Generator(np.random.PCG64(log["seed"]))
    n_y = rng.standard_normal(rows + 1) * SENSOR["noise"]
    n_i = rng.standard_normal(rows * M + 1) * CURRENT_NOISE
    n_u = rng.standard_normal(rows) * VOLTAGE_NOISE
    if not noisy:
        n_y[:], n_i[:], n_u[:] = 0.0, 0.0, 0.0
    delay = plant.sensor["delay"]
    h_max = Ti / substeps
    probe = log["probe"]

    s = [PLANT["x_post"], 0.0, 0.0, 0.0, 0.0]   # at rest on the post, no current
    hold = (0.0, 0.0, 0.0)                      # amplifier command c, a(t_0), t_0
    y = convert(plant.reading(s[0]) + n_y[0], ADC_Y, quantise)
    I_o = D_o = 0.0
    xhat_prev = None
    i_ref, i_ref_next = 0.0, 0.0   # the reference the inner loop uses, and the one just computed
    I_i = 0.0
    w_next = 0.0                   # the DAC value to apply at the next inner sample
    out = []
    for k in range(last):
        tk = k * To
        r = setpoint(log, tk)
        y_k = y
        engaged = tk >= log["t_on"] and (log["t_off"] is None or tk < log["t_off"])
        # The outer update at t_k from the reading y_k; its output is used from t_k + Ti.
        if engaged:
            xhat = (y - OUTER["cal_offset"]) / OUTER["cal_gain"]
            e = xhat - r
            if xhat_prev is None:
                xhat_prev = xhat
            D_o = OUTER["Tf"] / (OUTER["Tf"] + To) * D_o + OUTER["Kd"] / (OUTER["Tf"] + To) * (xhat - xhat_prev)
            xhat_prev = xhat
            raw = OUTER["i_ff"] + OUTER["Kp"] * e + I_o + D_o
            if probe and probe["into"] == "current":
                raw += probe_value(probe, tk)
            i_ref_next = min(max(raw, 0.0), OUTER["i_max"])
            if raw == i_ref_next:  # conditional integration (anti-windup)
                I_o += OUTER["Ki"] * To * e
        else:
            I_o = D_o = 0.0
            xhat_prev = None
            i_ref_next = 0.0
        q_start = s[4]
        i_logged = None
        for j in range(M):
            t = tk + j * Ti
            i_adc = convert(s[2] + n_i[k * M + j], ADC_I, quantise)
            if j == 0:
                i_logged = i_adc
            if j == 1:
                i_ref = i_ref_next
            # The inner update at t; its DAC value is applied at t + Ti (computation delay).
            w = w_next
            if engaged:
                e_i = i_ref - i_adc
                v_cmd = INNER["Kp"] * e_i + I_i + INNER["R_ff"] * i_ref
                if probe and probe["into"] == "drive":
                    v_cmd += probe_value(probe, t)
                limit = AMPLIFIER["limit"]
                if -limit < v_cmd < limit:  # conditional integration
                    I_i += INNER["Ki"] * Ti * e_i
                w_next = convert(v_cmd / AMPLIFIER["K"], DAC_V, quantise)
            else:
                I_i = 0.0
                w_next = convert(0.0, DAC_V, quantise)
            hold = (AMPLIFIER["K"] * w, plant.amplifier_at(t, hold), t)
            # The next reading, of x(t_(k+1) - delay), within this inner period or at its end.
            t_read = tk + To - delay
            at_end = abs(t_read - (t + Ti)) < 1e-12
            inside = t + 1e-12 < t_read < t + Ti - 1e-12
            def take(state, k=k):
                nonlocal y
                y = convert(plant.reading(state[0]) + n_y[k + 1], ADC_Y, quantise)
            s = integrate(plant, s, t, t + Ti, hold, h_max, [(t_read, take)] if inside else ())
            if at_end:
                take(s)
        u_mean = (s[4] - q_start) / To
        u = convert(u_mean + n_u[k], ADC_U, quantise)
        out.append((tk, r, y_k, u, i_logged))
    return out


# ---------------------------------------------------------------------------------------------
# The single loop of maglev's ball_levitator model (docs/ball_levitator.md §3), for the check
# that this plant agrees with `maglev simulate` where the models overlap (tests/datasets/
# ball_lab_logs_test.py): the position PID drives the amplifier directly, no converters.
def simulate_single_loop(model, duration, steps_per_sample=20):
    """Rows (t, r, y, u, i, x) at the controller's samples of a ball_levitator model given as a
    dict of its TOML sections (plant, amplifier of kind "voltage", sensor, controller without
    converters, experiment), from the loop at rest at r0."""
    from scipy.optimize import brentq
    pl, am, se, c, ex = (model[k] for k in ("plant", "amplifier", "sensor", "controller", "experiment"))
    if am["kind"] != "voltage" or c.get("adc_bits", 0) or c.get("dac_bits", 0) or c.get("delay_samples", 1) != 1:
        raise ValueError("simulate_single_loop: a voltage source, no converters, delay_samples = 1")
    truth = {"m": pl["m"], "g0": pl.get("gravity", 9.81), "R": pl["R"], "L_inf": pl["L_inf"], "k_F": pl["k_F"],
             "x0": pl.get("x0", 0.0), "n": 2.0, "D_ref": 1.0, "i_sat": pl.get("i_sat"),
             "tau_e": pl.get("tau_e", 0.0), "x_post": pl["gap_max"]}
    plant = Plant(truth, {"K": am["K_a"], "tau": am.get("tau_a", 0.0), "limit": am["limit"]},
                  {"gain": se["gain"], "offset": se.get("offset", 0.0), "curvature": 0.0, "delay": se.get("delay", 0.0)})

    def reference(t):
        r = ex["r0"]
        for time, level in zip(ex.get("step_times", []), ex.get("step_levels", [])):
            if t >= time:
                r = level
        if ex.get("multisine_count", 0):
            r += multisine(t, ex["multisine_amplitude"], ex["multisine_count"], ex.get("multisine_f_min", 0.5),
                           ex.get("multisine_f_max", 20.0))
        return r

    # The rest point: x where the reading meets the calibration at r0 (integral action), the
    # current whose force carries the ball there, the command that holds that current.
    Ts, gc, oc = c["Ts"], c["calibration_gain"], c.get("calibration_offset", 0.0)
    r0 = reference(0.0)
    x = (gc * r0 + oc - plant.sensor["offset"]) / plant.sensor["gain"]
    i = brentq(lambda i: plant.force(i, x) - truth["m"] * truth["g0"], 0.0, 100.0, xtol=1e-15, rtol=1e-15)
    w = truth["R"] * i / am["K_a"]
    s = [x, 0.0, i, i, 0.0]
    hold = (am["K_a"] * w, am["K_a"] * w, 0.0)
    integral = w - c.get("u_ff", 0.0)
    derivative, previous = 0.0, r0
    held = w
    reading = plant.reading(x)
    delay = plant.sensor["delay"]
    rows = []
    for k in range(int(math.floor(duration / Ts + 1e-9)) + 1):
        tk = k * Ts
        r = reference(tk)
        estimate = (reading - oc) / gc
        e = estimate - r
        Tf, Kd = c.get("Tf", 0.0), c.get("Kd", 0.0)
        derivative = Tf / (Tf + Ts) * derivative + Kd / (Tf + Ts) * (estimate - previous)
        previous = estimate
        u = min(max(c.get("u_ff", 0.0) + c["Kp"] * e + integral + derivative, c["u_min"]), c["u_max"])
        integral += c.get("Ki", 0.0) * Ts * e
        w, held = held, u
        rows.append((tk, r, reading, w, s[2], s[0]))
        hold = (am["K_a"] * w, plant.amplifier_at(tk, hold), tk)
        t_read = tk + Ts - delay
        h = Ts / steps_per_sample

        def take(state):
            nonlocal reading
            reading = plant.reading(state[0])
        s = integrate(plant, s, tk, tk + Ts, hold, h, [(t_read, take)] if delay > 0.0 else ())
        if delay == 0.0:
            take(s)
    return rows


def write_log(path, rows, log):
    with open(path, "w") as f:
        f.write("# lab-like log of a ball levitator (synthetic): datasets/ball_levitator/lab_logs/README.md\n")
        f.write("# generate_lab_logs.py, seed %d; t [s], r position reference [m], y position sensor ADC [V],\n" % log["seed"])
        f.write("# u coil voltage, mean over [t, t + 1 ms) [V], i coil current ADC [A]\n")
        f.write("t,r,y,u,i\n")
        for t, r, y, u, i in rows:
            f.write("%.3f,%.7f,%.6f,%.4f,%.5f\n" % (t, r, y, u, i))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out-dir", default=HERE)
    ap.add_argument("--only", default="")
    ap.add_argument("--until", type=float)
    ap.add_argument("--without", default="")
    ap.add_argument("--substeps", type=int, default=4)
    a = ap.parse_args(argv)
    without = [w for w in a.without.split(",") if w]
    for w in without:
        if w not in EFFECTS:
            ap.error("--without: unknown effect '%s' (%s)" % (w, ", ".join(EFFECTS)))
    only = [o for o in a.only.split(",") if o]
    os.makedirs(a.out_dir, exist_ok=True)
    for log in LOGS:
        if only and log["file"] not in only:
            continue
        rows = simulate_log(log, without, a.substeps, a.until)
        write_log(os.path.join(a.out_dir, log["file"]), rows, log)
        print("%s: %d rows" % (log["file"], len(rows)), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
