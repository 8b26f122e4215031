"""The Python module maglev (docs/python.md): every verb, the two error types, the results' files
equal to the CLI's to the last bit, Ctrl-C, and the example of docs/python.md.

Run by ctest (python.Module) with PYTHONPATH at the built module, MAGLEV_CLI the built CLI and
MAGLEV_SOURCE_DIR the repository. Each expectation says where it comes from.
"""
import json
import math
import os
import re
import subprocess
import sys
import threading
import time
import _thread
import tomllib

import numpy as np
import pytest

maglev = pytest.importorskip("maglev", reason="the module maglev was not built (PYTHONPATH=<build>/python)")

SOURCE = os.environ.get("MAGLEV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("MAGLEV_CLI", "maglev")
RING = os.path.join(SOURCE, "datasets/thomson_ring/maximov2020.toml")
GEOMETRY = os.path.join(SOURCE, "datasets/thomson_ring/maximov2020_geometry.toml")
LC = os.path.join(SOURCE, "datasets/tuned_lc/jin_higuchi1996.toml")
HELD_OUT = os.path.join(SOURCE, "datasets/thomson_ring/traces/held_out_150V.csv")
HEIGHTS = os.path.join(SOURCE, "datasets/thomson_ring/heights_synthetic.csv")
GAP = os.path.join(SOURCE, "datasets/tuned_lc/inductance_gap.csv")


def run_cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, cwd=SOURCE)


def without(text, *keys):
    """The JSON text without the lines of these keys (wall times, the command)."""
    return "".join(line for line in text.splitlines(True)
                   if not any(line.lstrip().startswith(f'"{k}"') for k in keys))


def read_csv(path):
    """A CSV with '#' comment lines and a header row, as a structured array (empty cells: NaN)."""
    with open(path) as f:
        return np.genfromtxt([line for line in f if not line.startswith("#")], delimiter=",", names=True)


def toml(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


# --- models -------------------------------------------------------------------------------

def test_model_parameters_are_the_files_values_and_edits_are_written():
    model = maglev.Model(RING)
    assert model.system == "thomson_ring"
    # Expectation: the model file parsed independently by Python's tomllib.
    ring = toml(RING)
    flat = {k: v for table in ring.values() if isinstance(table, dict) for k, v in table.items()}
    for name in ("R1", "l1", "R2", "m"):
        assert model[name] == flat[name], name
    assert model.units["R1"] == "ohm" or model.units["R1"].lower().startswith("ohm")
    model["R1"] = 12.5
    assert model.parameters["R1"] == 12.5
    edited = tomllib.loads(model.to_toml())
    assert any(isinstance(t, dict) and t.get("R1") == 12.5 for t in edited.values())
    # The edited model drives the verbs: a round trip through from_toml keeps the value.
    assert maglev.Model.from_toml(model.to_toml())["R1"] == 12.5


def test_model_errors_are_input_errors_with_the_clis_message():
    with pytest.raises(maglev.InputError, match="R9"):
        maglev.Model(RING)["R9"] = 1.0
    with pytest.raises(maglev.InputError):
        maglev.Model(RING)["R1"] = -1.0  # a resistance must be positive (the rig's CheckValues)
    missing = os.path.join(SOURCE, "no_such_model.toml")
    cli = run_cli("equilibrium", "--model", missing)
    with pytest.raises(maglev.InputError) as e:
        maglev.Model(missing)
    assert isinstance(e.value, maglev.Error)
    # CLI11 rejects the missing file itself; the library's message names the file as well.
    assert missing in str(e.value) and cli.returncode == 2


# --- simulate -----------------------------------------------------------------------------

def test_simulate_ring_arrays_follow_the_supply_and_match_the_cli(tmp_path):
    run = maglev.simulate(RING, duration=0.05, rate=2000.0)
    assert set(run) == {"t", "v", "i1", "i2", "z", "zdot"}
    t, v = run["t"], run["v"]
    assert isinstance(v, np.ndarray) and v.dtype == np.float64 and not v.flags.owndata  # no copy
    # Expectation: the supply is sqrt(2) V_rms cos(2 pi f t + phase) (ring/ring_model.h, eq 1 of
    # the ring paper) with the file's V_rms, f and phase.
    supply = toml(RING)["supply"]
    expected = math.sqrt(2) * supply["V_rms"] * np.cos(2 * np.pi * supply["f"] * t + supply.get("phase", 0.0))
    assert np.max(np.abs(v - expected)) <= 1e-9 * math.sqrt(2) * supply["V_rms"]
    # The same library call as `maglev simulate` (its CSV holds 17 significant digits).
    out = tmp_path / "run.csv"
    assert run_cli("simulate", "--model", RING, "--duration", "0.05", "--rate", "2000", "--out", str(out)).returncode == 0
    cli = read_csv(out)
    for column in ("i1", "z"):
        np.testing.assert_allclose(run[column], cli[column], rtol=1e-14, atol=1e-300)


def test_simulate_with_noise_and_camera_rate_is_the_clis_measurement(tmp_path):
    options = dict(duration=0.1, rate=2000.0, noise={"i1": 0.05, "z": 0.001}, seed=3, z_rate=120.0)
    measured = maglev.simulate(RING, **options)
    out = tmp_path / "noisy.csv"
    cli = run_cli("simulate", "--model", RING, "--duration", "0.1", "--rate", "2000", "--noise", "i1=0.05,z=0.001",
                  "--seed", "3", "--z-rate", "120", "--out", str(out))
    assert cli.returncode == 0, cli.stderr
    # The same seeded measurement (identify/measurement_noise.h), written with 17 digits.
    written = read_csv(out)
    for column in measured:
        np.testing.assert_array_equal(measured[column], written[column])
    # Independent expectations: the noise is the run plus N(0, 0.05 A) on i1 (201 rows: the
    # sample sd within 4 standard errors, sqrt(1/(2 n)) relative, of 0.05), and z is sampled
    # only at the 120 Hz camera's frames: 0.1 s x 120 Hz = 12 frames after t = 0 (+- 1).
    clean = maglev.simulate(RING, duration=0.1, rate=2000.0)
    noise = measured["i1"] - clean["i1"]
    assert abs(np.std(noise) / 0.05 - 1) < 4 * math.sqrt(1 / (2 * noise.size))
    assert abs(np.count_nonzero(np.isfinite(measured["z"])) - 13) <= 1
    with pytest.raises(maglev.InputError, match="--noise"):
        maglev.simulate(RING, duration=0.01, noise="i1")


def test_simulate_with_a_supply_trace_is_driven_by_it_and_matches_the_cli(tmp_path):
    # A measured supply: the model's sinusoid at 150 V sampled at 10 kHz, given as arrays and
    # as the CSV the CLI reads.
    t = np.arange(0, 501) / 10000.0
    supply = toml(RING)["supply"]
    v = math.sqrt(2) * 150.0 * np.cos(2 * np.pi * supply["f"] * t + supply.get("phase", 0.0))
    path = tmp_path / "supply.csv"
    path.write_text("t,v\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, v)))
    run = maglev.simulate(RING, supply_trace={"t": t, "v": v}, duration=0.05, rate=2000.0)
    # Expectation: linear interpolation of the trace, exact at its own samples (every 5th row).
    np.testing.assert_allclose(run["v"], v[::5], rtol=0, atol=1e-12 * 150)
    out = tmp_path / "run.csv"
    cli = run_cli("simulate", "--model", RING, "--supply-trace", str(path), "--duration", "0.05", "--rate", "2000",
                  "--out", str(out))
    assert cli.returncode == 0, cli.stderr
    # The same default method (adams with a supply trace) and library call.
    np.testing.assert_allclose(run["i1"], read_csv(out)["i1"], rtol=1e-14, atol=1e-300)
    cli = run_cli("simulate", "--model", RING, "--supply-trace", str(path), "--V-rms", "100")
    assert cli.returncode == 2
    with pytest.raises(maglev.InputError) as e:
        maglev.simulate(RING, supply_trace=str(path), V_rms=100.0)
    assert cli.stderr.strip() == "maglev: error: " + str(e.value)


def test_simulate_tuned_lc_columns():
    run = maglev.simulate(LC, duration=0.01, samples_per_period=20)
    assert set(run) == {"t", "e", "i", "x"}
    # Expectation: samples at t_k = k / (f samples_per_period) (tuned_lc/simulation.h).
    f = toml(LC)["supply"]["f"] if "supply" in toml(LC) else None
    if f:
        np.testing.assert_allclose(np.diff(run["t"]), 1.0 / (20 * f), rtol=1e-9)


# --- equilibrium, roots, design -----------------------------------------------------------

def test_equilibrium_fields_match_the_clis_json():
    result = maglev.equilibrium(RING, V_rms=[150.0])
    cli = run_cli("equilibrium", "--model", RING, "--V-rms", "150", "--json", "-")
    assert cli.returncode == 0
    # The same writer and the CLI's command line ("--json -": the JSON it prints): byte for byte.
    assert result.to_json() == cli.stdout
    eq = json.loads(result.to_json())
    assert result.fields() == eq


def test_roots_match_the_clis_and_are_the_polynomials_roots():
    result = maglev.roots(LC)
    cli = run_cli("roots", "--model", LC, "--json")
    assert cli.returncode == 0
    assert result.to_json() == cli.stdout  # byte for byte, the command line too
    gains = maglev.roots(LC, Kp=1.5, n=4)
    cli = run_cli("roots", "--model", LC, "--Kp", "1.5", "--n", "4", "--json")
    assert gains.to_json() == cli.stdout
    # Expectation: the spectral abscissa is the largest real part of the roots [re, im], and the
    # real polynomial's complex roots come in conjugate pairs.
    assert result.spectral_abscissa == max(re for re, im in result.roots)
    assert sorted(im for re, im in result.roots) == pytest.approx(sorted(-im for re, im in result.roots))


def test_design_matches_the_clis_and_roots_confirm_its_gains(tmp_path):
    out = tmp_path / "design.json"
    result = maglev.design(LC, sign="both", seed=1, json=str(tmp_path / "py.json"))
    cli = run_cli("design", "--model", LC, "--sign", "both", "--json", str(out))
    assert cli.returncode == 0, cli.stderr
    # The same search, writer and command line (json= is the CLI's --json): byte for byte but
    # for the wall time; the file json= names is to_json().
    assert without(result.to_json(), "seconds") == without(out.read_text(), "seconds").replace(str(out), str(tmp_path / "py.json"))
    assert (tmp_path / "py.json").read_text() == result.to_json()
    assert result.status == "ok" and result.spectral_abscissa < 0
    # Independent check: the characteristic polynomial's roots with those gains (roots verb)
    # have the design's spectral abscissa.
    roots = maglev.roots(LC, Kp=result.Kp, T=result.T, n=result.n, sign=result.sign)
    assert roots.spectral_abscissa == pytest.approx(result.spectral_abscissa, rel=1e-9)
    assert max(re for re, im in roots.roots) == pytest.approx(result.spectral_abscissa, rel=1e-12)


def test_design_that_cannot_succeed_is_a_failed_job_with_the_clis_message_and_file(tmp_path):
    # min_damping 0.99 with the gain ceiling near 0: no gains can meet it (design exits 1 in the CLI).
    with pytest.raises(maglev.JobFailed) as e:
        maglev.design(LC, Kp=(0.0, 1e-6), min_damping=0.99, json=str(tmp_path / "py.json"))
    assert isinstance(e.value, maglev.Error) and not isinstance(e.value, maglev.InputError)
    cli = run_cli("design", "--model", LC, "--Kp", "0:1e-6", "--min-damping", "0.99", "--json", str(tmp_path / "cli.json"))
    assert cli.returncode == 1
    assert cli.stderr.strip().splitlines()[-1] == "maglev: failed: " + str(e.value)
    # Like the CLI, the failed design's file is written, with the reason.
    failed = json.loads((tmp_path / "py.json").read_text())
    assert failed["status"] == "failed" and failed["failure"] == str(e.value)


def test_design_robust_from_an_identification_equals_the_cli_and_its_sets(tmp_path):
    # identify R, m of the tuned-LC rig from a short noise-free run, then design against draws
    # from that fit's uncertainty (tests/tuned_lc/identified_sets_test.cc does the same in C++).
    run = maglev.simulate(LC, duration=0.05)
    fit = maglev.identify(LC, run, ["R", "m"], noise={"i": 0.01, "x": 2e-8})
    results, fitted = tmp_path / "identify.json", tmp_path / "fitted.toml"
    fit.save(str(results))
    fitted.write_text(fit.fitted_model)
    out = tmp_path / "cli.json"
    result = maglev.design(str(fitted), sign=1, robust_from=str(results), robust_samples=6, json=str(out))
    cli = run_cli("design", "--model", str(fitted), "--sign", "1", "--robust-from", str(results),
                  "--robust-samples", "6", "--json", str(out))
    assert cli.returncode == 0, cli.stderr
    # The same draws (design/identified_sets.h), search and file: byte for byte but the wall time.
    assert without(result.to_json(), "seconds") == without(out.read_text(), "seconds")
    sets = result.robust_from["sets"]
    assert len(sets) == 6 and all(set(drawn) == {"R", "m"} for drawn in sets)
    # Independent check: the design's worst abscissa is the largest spectral abscissa of the
    # roots verb over the nominal model and the six drawn sets (edited into the model).
    worst = maglev.roots(str(fitted), Kp=result.Kp, T=result.T, n=result.n, sign=result.sign).spectral_abscissa
    for drawn in sets:
        model = maglev.Model(str(fitted))
        for name in ("R", "m"):
            model[name] = drawn[name]
        worst = max(worst, maglev.roots(model, Kp=result.Kp, T=result.T, n=result.n, sign=result.sign).spectral_abscissa)
    assert result.spectral_abscissa == pytest.approx(worst, rel=1e-9)


def test_design_robust_from_a_fit_of_another_rig_is_an_input_error_with_the_clis_message(tmp_path):
    data = read_csv(HEIGHTS)
    other = tmp_path / "fit.json"
    maglev.fit_semi_empirical(data["z"], data["V_rms"]).save(str(other))
    cli = run_cli("design", "--model", LC, "--robust-from", str(other), "--json", str(tmp_path / "d.json"))
    assert cli.returncode == 2
    with pytest.raises(maglev.InputError) as e:
        maglev.design(LC, robust_from=str(other))
    assert cli.stderr.strip() == "maglev: error: " + str(e.value)


def test_bad_design_bounds_are_input_errors():
    with pytest.raises(maglev.InputError, match="design"):
        maglev.design(LC, Kp=(5.0, 1.0))


# --- inductance and the curve fits --------------------------------------------------------

def test_inductance_slope_is_the_derivative_of_m():
    z = np.linspace(0.010, 0.012, 5)
    curve = maglev.inductance(GEOMETRY, z, rel_tol=1e-9)
    assert set(curve) >= {"z", "M", "dM_dz", "M_air", "M_core"}
    np.testing.assert_array_equal(curve["z"], z)
    # Expectation: dM/dz equals the central difference of M (step 0.5 mm: truncation ~h^2 M''').
    fd = (curve["M"][2:] - curve["M"][:-2]) / (z[2:] - z[:-2])
    np.testing.assert_allclose(curve["dM_dz"][1:-1], fd, rtol=1e-3)
    np.testing.assert_allclose(curve["M"], curve["M_air"] + curve["M_core"], rtol=1e-15)


def test_fit_semi_empirical_is_the_least_squares_line():
    data = read_csv(HEIGHTS)
    result = maglev.fit_semi_empirical(data["z"], data["V_rms"])
    # Expectation: numpy's ordinary least squares line V = gamma z + delta (eq 50, absolute noise).
    gamma, delta = np.polyfit(data["z"], data["V_rms"], 1)
    assert result.parameters["gamma"]["value"] == pytest.approx(gamma, rel=1e-7)
    assert result.parameters["delta"]["value"] == pytest.approx(delta, rel=1e-7)
    assert set(result.fields()) >= {"parameters", "correlation", "statistics", "identifiability"}


def test_fit_exponential_recovers_a_noise_free_curve():
    # Expectation: eq 12 M = alpha1 exp(-beta1 z) + alpha2 exp(-beta2 z) with chosen values.
    z = np.linspace(0.0, 0.1, 40)
    truth = dict(alpha1=3e-4, beta1=20.0, alpha2=2e-4, beta2=90.0)
    M = truth["alpha1"] * np.exp(-truth["beta1"] * z) + truth["alpha2"] * np.exp(-truth["beta2"] * z)
    result = maglev.fit_exponential(z, M)
    for name, value in truth.items():
        assert result.parameters[name]["value"] == pytest.approx(value, rel=1e-5), name


def test_fit_inductance_gap_recovers_the_generating_curve():
    data = read_csv(GAP)
    result = maglev.fit_inductance_gap(data["x"], data["L"], x_e=1.4e-3)
    # Expectation: the file's header, L_inf = 0.005975 H (L times 1 + N(0, 0.1 %)).
    p = result.parameters
    assert abs(p["L_inf"]["value"] - 0.005975) < 5 * p["L_inf"]["std_error"] + 1e-9


def test_shape_errors_are_input_errors():
    with pytest.raises(maglev.InputError):
        maglev.fit_semi_empirical(np.zeros(3), np.zeros(4))


# --- identify -----------------------------------------------------------------------------

IDENTIFY = dict(starts=2, seed=3, threads=1, max_iterations=20)


def test_identify_writes_the_clis_file_to_the_last_bit(tmp_path):
    out = tmp_path / "cli.json"
    cli = run_cli("identify", "--model", RING, "--trace", HELD_OUT, "--free", "R1,beta", "--starts", "2",
                  "--seed", "3", "--threads", "1", "--max-iterations", "20", "--bounds", "R1=5:20",
                  "--noise", "i1=0.05,z=0.001", "--json", str(out))
    assert cli.returncode == 0, cli.stderr
    # Options as Python values: lists and dicts become the CLI's text (the recorded command too).
    result = maglev.identify(RING, [HELD_OUT], ["R1", "beta"], bounds={"R1": (5, 20)},
                             noise={"i1": 0.05, "z": 0.001}, **IDENTIFY)
    # Byte for byte, but for the wall time of the fit.
    assert without(result.to_json(), "seconds") == without(out.read_text(), "seconds")
    assert result.command.startswith("maglev identify --model ")
    assert {n for n, p in result.parameters.items() if not p["fixed"]} == {"R1", "beta"}
    assert "fitted by maglev identify" in result.fitted_model
    assert set(result.fitted_traces[0]) >= {"t", "i1", "z"}


def test_identify_from_numpy_arrays_equals_identify_from_the_file():
    data = read_csv(HELD_OUT)  # empty z cells: NaN
    arrays = {name: data[name] for name in data.dtype.names}
    from_file = maglev.identify(RING, HELD_OUT, "R1", starts=1, threads=1, max_iterations=20)
    from_arrays = maglev.identify(RING, arrays, "R1", starts=1, threads=1, max_iterations=20)
    # 17 significant digits round-trip every double: the same fit, to the last bit.
    assert from_arrays.parameters["R1"]["value"] == from_file.parameters["R1"]["value"]


def test_identify_input_error_has_the_clis_message():
    cli = run_cli("identify", "--model", RING, "--trace", HELD_OUT, "--free", "R9", "--json", "/tmp/unused.json")
    assert cli.returncode == 2
    with pytest.raises(maglev.InputError) as e:
        maglev.identify(RING, HELD_OUT, "R9")
    assert cli.stderr.strip() == "maglev: error: " + str(e.value)
    with pytest.raises(maglev.InputError, match="unknown option"):
        maglev.identify(RING, HELD_OUT, "R1", no_such_option=1)


def seconds_until_idle(limit):
    """Seconds until this process uses under 20 % of a core over 0.1 s (inf if not within `limit`)."""
    start = time.perf_counter()
    while time.perf_counter() - start < limit:
        cpu = time.process_time()
        time.sleep(0.1)
        if time.process_time() - cpu < 0.02:
            return time.perf_counter() - start
    return math.inf


def test_identify_is_interrupted_by_ctrl_c():
    # _thread.interrupt_main() is what the SIGINT handler does: the fit stops at its next
    # progress report and KeyboardInterrupt reaches the caller.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            maglev.identify(RING, HELD_OUT, "R1,beta,l1", starts=8, threads=1, max_iterations=200)
        # Raised by the module from inside the fit (a signal noticed only after the call
        # returned would be a bare KeyboardInterrupt).
        assert "interrupted" in str(e.value)
    finally:
        timer.cancel()
    # The fit itself stops at its next progress report, after the Levenberg-Marquardt step in
    # hand (measured 0.8 s): the process is idle within 5 s, before the next test measures CPU.
    assert seconds_until_idle(5.0) < 5.0


# --- validate -----------------------------------------------------------------------------

def test_validate_writes_the_clis_file_and_its_fit_percent_is_the_predictions(tmp_path):
    out = tmp_path / "validate.json"
    cli = run_cli("validate", "--model", RING, "--trace", HELD_OUT, "--noise", "i1=0.05,z=0.001", "--json", str(out))
    assert cli.returncode == 0, cli.stderr
    result = maglev.validate(RING, HELD_OUT, noise={"i1": 0.05, "z": 0.001})
    # Byte for byte, but for the wall time.
    assert without(result.to_json(), "seconds") == without(out.read_text(), "seconds")
    assert result.command.startswith("maglev validate --model ")
    # Independent expectation: NRMSE fit % = 100 (1 - |y - y_model| / |y - mean y|) (MATLAB's
    # compare), recomputed from the measured trace and the predicted one at its sampled rows.
    data = read_csv(HELD_OUT)
    predicted = result.predicted_traces[0]
    for channel in result.statistics["channels"]:
        name = channel["channel"]
        y = data[name]
        rows = np.isfinite(y)
        residual = np.linalg.norm(y[rows] - predicted[name][rows])
        fit = 100 * (1 - residual / np.linalg.norm(y[rows] - y[rows].mean()))
        assert channel["fit_percent"] == pytest.approx(fit, rel=1e-9), name
    assert result.predicted_csv[0].startswith("# the model's prediction at the rows of " + HELD_OUT)


def test_validate_input_error_has_the_clis_message(tmp_path):
    cli = run_cli("validate", "--model", RING, "--trace", HELD_OUT, "--noise", "q=1")
    assert cli.returncode == 2
    with pytest.raises(maglev.InputError) as e:
        maglev.validate(RING, [HELD_OUT], noise="q=1")
    assert cli.stderr.strip() == "maglev: error: " + str(e.value)
    with pytest.raises(maglev.InputError, match="unknown option"):
        maglev.validate(RING, HELD_OUT, free="R1")


def test_validate_reads_the_new_trace_dialects_as_the_cli_does(tmp_path):
    # The headerless Latin-1 log of datasets/dialects mapped by position, and its MAT v5 matrix
    # with --sample-time: the keywords are the CLI's options; the results equal the CLI's.
    ball = os.path.join(SOURCE, "datasets/ball_levitator/quanser_maglev.toml")
    log = os.path.join(SOURCE, "datasets/dialects/headerless_latin1_100hz.txt")
    mat = os.path.join(SOURCE, "datasets/dialects/ball_matrix_v5.mat")
    out = tmp_path / "validate.json"
    cli = run_cli("validate", "--model", ball, "--trace", log, "--columns", "t=1,r=2,y=3,u=4,i=5", "--no-header",
                  "--encoding", "latin-1", "--json", str(out))
    assert cli.returncode == 0, cli.stderr
    result = maglev.validate(ball, log, columns="t=1,r=2,y=3,u=4,i=5", no_header=True, encoding="latin-1")
    assert without(result.to_json(), "seconds") == without(out.read_text(), "seconds")
    from_mat = maglev.validate(ball, mat, columns="r=result[1]:mm,y=result[2],u=result[3],i=result[4]:mA",
                               sample_time=0.01)
    # The same samples (t from --sample-time to within 1e-12): the same prediction statistics.
    for a, b in zip(from_mat.statistics["channels"], result.statistics["channels"]):
        assert a["channel"] == b["channel"]
        assert a["fit_percent"] == pytest.approx(b["fit_percent"], rel=1e-9)
        assert a["chi2_per_sample"] == pytest.approx(b["chi2_per_sample"], rel=1e-9)
    with pytest.raises(maglev.InputError, match="--thousands-separator"):
        maglev.validate(ball, log, columns="t=1,r=2,y=3,u=4,i=5", thousands_separator="dot")


# --- Ctrl-C of the calls without progress reports -------------------------------------------

def interrupted_after(seconds, call):
    """Runs call() with Ctrl-C (what the SIGINT handler does) after `seconds`; the time it took."""
    timer = threading.Timer(seconds, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            call()
        assert "interrupted" in str(e.value)  # raised by the module, not noticed after the call
    finally:
        timer.cancel()
    return time.perf_counter() - start


def test_an_equilibrium_scan_stops_on_ctrl_c():
    voltages = np.linspace(100.0, 200.0, 100000)  # about 0.05 ms each: ~5 s in all
    took = interrupted_after(0.3, lambda: maglev.equilibrium(RING, V_rms=voltages))
    # The caller checks every 50 ms (python/maglev_module.cc RunReleased): back within 0.5 s.
    assert took < 0.8
    # The scan itself stops after its current voltage: the process is idle afterwards
    # (CPU time over 0.5 s of sleep well below the 0.5 s a running scan would use).
    time.sleep(0.1)
    cpu = time.process_time()
    time.sleep(0.5)
    assert time.process_time() - cpu < 0.2


def test_inductance_returns_on_ctrl_c():
    z = np.linspace(0.0, 0.3, 20000)  # about 1.5 s of M(z)
    took = interrupted_after(0.2, lambda: maglev.inductance(GEOMETRY, z))
    assert took < 0.7  # the M(z) loop has no progress report: it ends in the background


# --- report -------------------------------------------------------------------------------

def test_report_of_result_objects(tmp_path):
    data = read_csv(HEIGHTS)
    result = maglev.fit_semi_empirical(data["z"], data["V_rms"])
    out = maglev.report([result], str(tmp_path / "report.html"))
    html = open(out).read()
    assert "<html" in html.lower() and "gamma" in html


# --- docs/python.md -----------------------------------------------------------------------

def test_the_example_in_docs_python_md_runs(tmp_path):
    text = open(os.path.join(SOURCE, "docs/python.md")).read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no python example"
    script = tmp_path / "example.py"
    script.write_text(blocks[0])
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=SOURCE,
                          env={**os.environ, "MPLBACKEND": "Agg", "MAGLEV_EXAMPLE_OUT": str(tmp_path)})
    assert done.returncode == 0, done.stderr
    assert "R1 =" in done.stdout
