#!/usr/bin/env python3
"""Monte-Carlo calibration audit of `maglev identify` (trace identification).

For each case: simulate a known truth with seeded noise (`maglev simulate --noise --seed s`),
identify from the start model (`maglev identify --json`), and over N seeds compare the spread of
the estimates with the reported standard errors:

  ratio    = sigma_emp / sigma_hat, sigma_emp the sample sd of the estimates, sigma_hat the rms
             of the reported standard errors; its 95 % band under calibration is
             sqrt(chi2_{0.025, 0.975; N-1} / (N-1)) (the sample variance of N normal draws);
  coverage = share of seeds with |estimate - truth| <= 1.96 sigma_hat_s; band: the central 95 %
             of Binomial(N, 0.95) / N;
  bias     = (mean - truth) / sigma_hat; band +-1.96 / sqrt(N) (the mean of N draws).

A value outside its band is marked with '*'. Usage:

  python3 bench/calibration/trace_fits.py [--maglev build/cli/maglev] [--n 200]
      [--cases lc,lc-32k,ring,ring-sensor] [--jobs 1] [--seed0 1]
  python3 bench/calibration/trace_fits.py --cases lc --rate 16000,32000 --noise-free   # bias only

Progress goes to stderr, the table (markdown) to stdout.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LC_START = os.path.join(ROOT, "datasets/tuned_lc/jin_higuchi1996.toml")
RING_TRUTH = os.path.join(ROOT, "datasets/thomson_ring/traces/truth.toml")

# The tuned-LC audit of tests/identify/lc_identification_test.cc: R, C, m a few per cent off
# Table I, 0.25 s of the controlled (growing) run from a 2 um gap offset, noise-free e.
LC_TRUTH = {"R": 17.1, "C": 9.70e-6, "m": 1.12}
# The ring of datasets/thomson_ring/traces/truth.toml, fitted from Table 1 values of R1, l1, beta.
RING_TRUTH_VALUES = {"R1": 10.6, "l1": 35.2e-3, "beta": 0.45, "i1.gain": 1.0, "i1.offset": 0.0,
                     "z.offset": 0.0}


def lc_case(rate):
    return {
        "name": "tuned_lc %g kHz" % (rate / 1000.0),
        "truth_file": "lc_truth.toml", "start": LC_START, "truth": LC_TRUTH,
        "simulate": ["--duration", "0.25", "--rate", "%g" % rate, "--gap-offset", "2e-6",
                     "--noise", "i=0.01,x=2e-8"],
        "identify": ["--free", "R,C,m", "--noise", "i=0.01,x=2e-8", "--gap-offset", "2e-6"],
    }


def ring_case(sensor):
    # 0.3 s of the 120 V switch-on at 5 kHz, z at 120 fps; v noise-free (it drives the model).
    free = "R1,l1,beta" + (",i1.gain,i1.offset,z.offset" if sensor else "")
    return {
        "name": "thomson_ring" + (" + sensors" if sensor else ""),
        "truth_file": None, "start": "ring_start.toml", "truth": RING_TRUTH_VALUES,
        "simulate": ["--V-rms", "120", "--duration", "0.3", "--rate", "5000",
                     "--noise", "i1=0.05,z=0.001", "--z-rate", "120", "--channels", "v,i1,z"],
        "identify": ["--free", free, "--noise", "i1=0.05,z=0.001"],
    }


def write_with(source, values, path):
    """`source` with the top-level-or-table keys in `values` replaced (one match each)."""
    text = open(source).read()
    for key, value in values.items():
        text, count = re.subn(r"(?m)^%s = [^#\n]*" % re.escape(key), "%s = %r  " % (key, value), text)
        if count != 1:
            sys.exit("trace_fits: cannot set %s in %s" % (key, source))
    open(path, "w").write(text)


def run_seed(maglev, case, truth_model, seed, workdir, noise_free):
    trace = os.path.join(workdir, "trace_%d.csv" % seed)
    out = os.path.join(workdir, "fit_%d.json" % seed)
    sim = list(case["simulate"])
    if noise_free:  # drop --noise (and keep the identify weights): a deterministic bias
        k = sim.index("--noise")
        del sim[k:k + 2]
    cmd = [maglev, "simulate", "--model", truth_model, "--seed", str(seed), "--out", trace] + sim
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("simulate (seed %d) failed: %s" % (seed, r.stderr.strip()))
    cmd = [maglev, "identify", "--model", case["start"], "--trace", trace, "--json", out,
           "--force"] + case["identify"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("identify (seed %d) failed: %s" % (seed, r.stderr.strip()))
    params = json.load(open(out))["parameters"]
    os.remove(trace)
    os.remove(out)
    return {name: (p["value"], p["std_error"]) for name, p in params.items() if not p["fixed"]}


def chi2_quantile(p, k):
    # Wilson-Hilferty: chi2_p ~ k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3, relative error < 1e-3 for k >= 30.
    z = {0.025: -1.959964, 0.975: 1.959964}[p]
    return k * (1.0 - 2.0 / (9.0 * k) + z * math.sqrt(2.0 / (9.0 * k))) ** 3


def binomial_band(n, p=0.95):
    # The smallest k_lo with P(K <= k_lo) >= 0.025 and k_hi with P(K <= k_hi) >= 0.975.
    cdf, lo, hi = 0.0, None, None
    for k in range(n + 1):
        cdf += math.comb(n, k) * p ** k * (1.0 - p) ** (n - k)
        if lo is None and cdf >= 0.025:
            lo = k
        if hi is None and cdf >= 0.975:
            hi = k
    return lo / n, hi / n


def summarise(case, results):
    n = len(results)
    rows = []
    r_lo = math.sqrt(chi2_quantile(0.025, n - 1) / (n - 1))
    r_hi = math.sqrt(chi2_quantile(0.975, n - 1) / (n - 1))
    c_lo, c_hi = binomial_band(n)
    b_hi = 1.959964 / math.sqrt(n)
    for name in results[0]:
        truth = case["truth"][name]
        values = [r[name][0] for r in results]
        errors = [r[name][1] for r in results]
        mean = sum(values) / n
        sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
        sigma_hat = math.sqrt(sum(e * e for e in errors) / n)
        cover = sum(abs(v - truth) <= 1.96 * e for v, e in zip(values, errors)) / n
        ratio, bias = sd / sigma_hat, (mean - truth) / sigma_hat
        mark = lambda ok: "" if ok else "*"
        rows.append("| %s | %d | %s | %.3f%s | %.3f%s | %+.2f%s | %.9g | %.3g |" % (
            case["name"], n, name, ratio, mark(r_lo <= ratio <= r_hi), cover,
            mark(c_lo <= cover <= c_hi), bias, mark(abs(bias) <= b_hi), mean, sigma_hat))
    band = "(N = %d: ratio in [%.3f, %.3f], coverage in [%.3f, %.3f], |bias| <= %.2f)" % (
        n, r_lo, r_hi, c_lo, c_hi, b_hi)
    return rows, band


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--maglev", default=os.path.join(ROOT, "build/cli/maglev"))
    ap.add_argument("--n", type=int, default=200, help="seeds per case (>= 2)")
    ap.add_argument("--cases", default="lc,lc-32k,ring,ring-sensor",
                    help="comma list of lc, lc-32k, ring, ring-sensor")
    ap.add_argument("--rate", default="", help="tuned_lc only: comma list of sample rates, Hz (replaces lc, lc-32k)")
    ap.add_argument("--noise-free", action="store_true",
                    help="simulate without noise (identify keeps its weights): one seed per case shows the bias")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--seed0", type=int, default=1)
    a = ap.parse_args()
    if a.n < 2 and not a.noise_free:
        sys.exit("trace_fits: --n must be >= 2")
    if not os.access(a.maglev, os.X_OK):
        sys.exit("trace_fits: --maglev %s is not an executable (build first)" % a.maglev)
    cases = []
    for c in a.cases.split(","):
        if c in ("lc", "lc-32k") and a.rate:
            continue
        table = {"lc": lambda: lc_case(16000.0), "lc-32k": lambda: lc_case(32000.0),
                 "ring": lambda: ring_case(False), "ring-sensor": lambda: ring_case(True)}
        if c not in table:
            sys.exit("trace_fits: --cases: unknown case '%s' (lc, lc-32k, ring, ring-sensor)" % c)
        cases.append(table[c]())
    cases += [lc_case(float(r)) for r in a.rate.split(",") if r]
    with tempfile.TemporaryDirectory(prefix="trace_fits_") as workdir:
        lc_truth = os.path.join(workdir, "lc_truth.toml")
        write_with(LC_START, LC_TRUTH, lc_truth)
        # The ring starts from the truth with the fitted R1, l1, beta at Table 1 (the other
        # parameters of truth.toml differ from Table 1 too, and are not fitted).
        ring_start = os.path.join(workdir, "ring_start.toml")
        write_with(RING_TRUTH, {"R1": 10.2, "l1": 36.303e-3, "beta": 0.404}, ring_start)
        for case in cases:
            if case["start"] == "ring_start.toml":
                case["start"] = ring_start
        print("| case | N | parameter | σ_emp/σ̂ | coverage ±1.96σ̂ | bias [σ̂] | mean | σ̂ |")
        print("|---|---|---|---|---|---|---|---|")
        bands = []
        for case in cases:
            truth_model = lc_truth if case["truth_file"] else RING_TRUTH
            n = 1 if a.noise_free else a.n
            seeds = range(a.seed0, a.seed0 + n)
            results = []
            with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
                futures = [pool.submit(run_seed, a.maglev, case, truth_model, s, workdir, a.noise_free)
                           for s in seeds]
                for k, f in enumerate(futures):
                    results.append(f.result())
                    sys.stderr.write("\r%s: %d/%d" % (case["name"], k + 1, n))
                    sys.stderr.flush()
            sys.stderr.write("\n")
            if a.noise_free:
                for name, (value, error) in results[0].items():
                    truth = case["truth"][name]
                    print("| %s (noise-free) | 1 | %s | | | %+.3f | %.9g | %.3g |" % (
                        case["name"], name, (value - truth) / error, value, error))
                continue
            rows, band = summarise(case, results)
            print("\n".join(rows))
            sys.stdout.flush()
            bands.append("%s %s" % (case["name"], band))
        for b in bands:
            print("\n" + b)


if __name__ == "__main__":
    main()
