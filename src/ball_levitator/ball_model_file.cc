// Reading and writing ball-levitator model files (format: docs/ball_levitator.md §6).
#include <cmath>
#include <cstdio>

#include "ball_levitator/ball_model.h"
#include "common/errors.h"
#include "io/model_sensors.h"
#include "io/model_system.h"
#include "io/toml_reader.h"

namespace maglev {
namespace {

constexpr const char* kNames[kBallNumSlots] = {"R",   "L_inf", "k_F",   "x0",   "m",      "K_a",
                                               "tau_a", "tau_e", "i_sat", "sensor_gain", "sensor_offset", "sensor_delay"};

}  // namespace

const char* BallSlotName(int slot) { return kNames[slot]; }

const char* BallSlotUnit(int slot, BallAmplifier amplifier) {
  switch (slot) {
    case kBallR: return "Ohm";
    case kBallLInf: return "H";
    case kBallForce: return "N m^2/A^2";
    case kBallX0: return "m";
    case kBallMass: return "kg";
    case kBallAmpGain: return amplifier == BallAmplifier::kVoltage ? "V/V" : "A/V";
    case kBallSatCurrent: return "A";
    case kBallSensorGain: return "V/m";
    case kBallSensorOffset: return "V";
    default: return "s";  // tau_a, tau_e, delay
  }
}

double BallExperiment::Reference(double t) const {
  double r = r0;
  for (const auto& [time, level] : steps)
    if (t >= time) r = level;
  for (int j = 1; j <= multisine_count; ++j) {
    // Log-spaced frequencies, Schroeder phases (a low crest factor).
    const double f = multisine_count == 1 ? multisine_f_min
                     : multisine_f_min * std::pow(multisine_f_max / multisine_f_min,
                                                  (j - 1.0) / (multisine_count - 1.0));
    const double phase = -M_PI * j * (j - 1.0) / multisine_count;
    r += multisine_amplitude * std::sin(2.0 * M_PI * f * t + phase);
  }
  return r;
}

BallModel LoadBallModel(const std::string& path) {
  TomlSection root = ParseModelFile(path, "ball_levitator");
  BallModel m;
  m.file = path;
  auto& v = m.values;
  {
    TomlSection s = root.Section("plant");
    v[kBallR] = s.InRange("R", 1e-3, 1e4, "Ohm");
    v[kBallLInf] = s.InRange("L_inf", 1e-6, 1e2, "H");
    v[kBallForce] = s.InRange("k_F", 1e-9, 1.0, "N m^2/A^2");
    v[kBallX0] = s.OptionalInRange("x0", 0.0, 0.1, "m").value_or(0.0);
    v[kBallMass] = s.InRange("m", 1e-5, 100.0, "kg");
    v[kBallEddyTau] = s.OptionalInRange("tau_e", 0.0, 1.0, "s").value_or(0.0);
    if (const auto is = s.OptionalInRange("i_sat", 1e-3, 1e3, "A")) {
      m.saturation = true;
      v[kBallSatCurrent] = *is;
    }
    m.gravity = s.OptionalInRange("gravity", 1.0, 30.0, "m/s^2").value_or(9.81);
    m.gap_max = s.InRange("gap_max", 1e-4, 1.0, "m");
    s.Finish();
  }
  {
    TomlSection s = root.Section("amplifier");
    const std::string kind = s.String("kind");
    if (kind == "voltage") m.amplifier = BallAmplifier::kVoltage;
    else if (kind == "current") m.amplifier = BallAmplifier::kCurrent;
    else s.Fail("kind", "must be \"voltage\" or \"current\", not \"" + kind + "\"");
    v[kBallAmpGain] = s.InRange("K_a", 1e-6, 1e4, m.amplifier == BallAmplifier::kVoltage ? "V/V" : "A/V");
    v[kBallAmpTau] = s.OptionalInRange("tau_a", 0.0, 1.0, "s").value_or(0.0);
    if (m.amplifier == BallAmplifier::kCurrent && !(v[kBallAmpTau] > 0.0))
      s.Fail("tau_a", "a current source needs its bandwidth: tau_a > 0");
    m.amp_limit = s.InRange("limit", 1e-6, 1e5, m.amplifier == BallAmplifier::kVoltage ? "V" : "A");
    s.Finish();
  }
  BallController& c = m.controller;
  {
    TomlSection s = root.Section("controller");
    c.Ts = s.InRange("Ts", 1e-6, 1.0, "s");
    c.Kp = s.Number("Kp");
    c.Ki = s.OptionalNumber("Ki").value_or(0.0);
    c.Kd = s.OptionalNumber("Kd").value_or(0.0);
    c.Tf = s.OptionalInRange("Tf", 0.0, 10.0, "s").value_or(0.0);
    c.Tr = s.OptionalInRange("Tr", 0.0, 100.0, "s").value_or(0.0);
    c.u_ff = s.OptionalNumber("u_ff").value_or(0.0);
    c.calibration_gain = s.Number("calibration_gain");
    if (c.calibration_gain == 0.0) s.Fail("calibration_gain", "must not be 0");
    c.calibration_offset = s.OptionalNumber("calibration_offset").value_or(0.0);
    c.u_min = s.Number("u_min");
    c.u_max = s.Number("u_max");
    if (!(c.u_max > c.u_min)) s.Fail("u_max", "must be > u_min");
    c.delay_samples = static_cast<int>(s.OptionalInteger("delay_samples").value_or(1));
    if (c.delay_samples != 0 && c.delay_samples != 1) s.Fail("delay_samples", "must be 0 or 1");
    c.adc_bits = static_cast<int>(s.OptionalInteger("adc_bits").value_or(0));
    c.dac_bits = static_cast<int>(s.OptionalInteger("dac_bits").value_or(0));
    if (c.adc_bits < 0 || c.adc_bits > 32) s.Fail("adc_bits", "must be 0 (none) to 32");
    if (c.dac_bits < 0 || c.dac_bits > 32) s.Fail("dac_bits", "must be 0 (none) to 32");
    // The ranges are required with a quantiser and optional (kept, unused) without one.
    auto range = [&](const char* lo_key, const char* hi_key, int bits, double* lo, double* hi) {
      if (bits > 0 || s.Has(lo_key) || s.Has(hi_key)) {
        *lo = s.Number(lo_key);
        *hi = s.Number(hi_key);
        if (!(*hi > *lo)) s.Fail(hi_key, std::string("must be > ") + lo_key);
      }
    };
    range("adc_min", "adc_max", c.adc_bits, &c.adc_min, &c.adc_max);
    range("dac_min", "dac_max", c.dac_bits, &c.dac_min, &c.dac_max);
    s.Finish();
  }
  {
    TomlSection s = root.Section("sensor");
    v[kBallSensorGain] = s.Number("gain");
    if (v[kBallSensorGain] == 0.0) s.Fail("gain", "must not be 0");
    v[kBallSensorOffset] = s.OptionalNumber("offset").value_or(0.0);
    v[kBallSensorDelay] = s.OptionalInRange("delay", 0.0, c.Ts * (1.0 - 1e-9), "s (below the sample period)")
                              .value_or(0.0);
    s.Finish();
  }
  if (auto s = root.OptionalSection("experiment")) {
    BallExperiment& e = m.experiment;
    e.r0 = s->InRange("r0", 1e-5, m.gap_max, "m");
    const std::vector<double> times = s->Numbers("step_times"), levels = s->Numbers("step_levels");
    if (times.size() != levels.size()) s->Fail("step_levels", "needs one level per entry of step_times");
    for (size_t k = 0; k < times.size(); ++k) {
      if (!(levels[k] > 0.0 && levels[k] < m.gap_max)) s->Fail("step_levels", "each level must lie in (0, gap_max)");
      e.steps.push_back({times[k], levels[k]});
    }
    e.multisine_amplitude = s->OptionalInRange("multisine_amplitude", 0.0, m.gap_max, "m").value_or(0.0);
    e.multisine_count = static_cast<int>(s->OptionalInteger("multisine_count").value_or(0));
    if (e.multisine_count < 0 || e.multisine_count > 1000) s->Fail("multisine_count", "must be 0 to 1000");
    e.multisine_f_min = s->OptionalInRange("multisine_f_min", 1e-3, 1e4, "Hz").value_or(0.5);
    e.multisine_f_max = s->OptionalInRange("multisine_f_max", e.multisine_f_min, 1e4, "Hz").value_or(20.0);
    e.duration = s->OptionalInRange("duration", 1e-3, 1e3, "s").value_or(2.0);
    s->Finish();
  }
  AcceptSensorsTable(root);  // [sensors]: io/model_sensors.h
  root.Finish();
  return m;
}

std::string FormatBallModel(const BallModel& m, const std::vector<std::string>& header) {
  std::string t;
  for (const std::string& line : header) t += "# " + line + "\n";
  char b[160];
  auto key = [&](const char* name, double value, const char* unit) {
    std::snprintf(b, sizeof b, "%s = %.17g  # %s\n", name, value, unit);
    t += b;
  };
  const auto& v = m.values;
  const BallController& c = m.controller;
  t += "system = \"ball_levitator\"\n\n[plant]\n";
  key("R", v[kBallR], "Ohm");
  key("L_inf", v[kBallLInf], "H");
  key("k_F", v[kBallForce], "N m^2/A^2");
  key("x0", v[kBallX0], "m");
  key("m", v[kBallMass], "kg");
  key("tau_e", v[kBallEddyTau], "s");
  if (m.saturation) key("i_sat", v[kBallSatCurrent], "A");
  key("gravity", m.gravity, "m/s^2");
  key("gap_max", m.gap_max, "m");
  t += std::string("\n[amplifier]\nkind = \"") + (m.amplifier == BallAmplifier::kVoltage ? "voltage" : "current") + "\"\n";
  key("K_a", v[kBallAmpGain], BallSlotUnit(kBallAmpGain, m.amplifier));
  key("tau_a", v[kBallAmpTau], "s");
  key("limit", m.amp_limit, m.amplifier == BallAmplifier::kVoltage ? "V" : "A");
  t += "\n[sensor]\n";
  key("gain", v[kBallSensorGain], "V/m");
  key("offset", v[kBallSensorOffset], "V");
  key("delay", v[kBallSensorDelay], "s");
  t += "\n[controller]\n";
  key("Ts", c.Ts, "s");
  key("Kp", c.Kp, "V/m");
  key("Ki", c.Ki, "V/(m s)");
  key("Kd", c.Kd, "V s/m");
  key("Tf", c.Tf, "s");
  if (c.Tr > 0.0) key("Tr", c.Tr, "s");  // the reference prefilter (written only when there is one)
  key("u_ff", c.u_ff, "V");
  key("calibration_gain", c.calibration_gain, "V/m");
  key("calibration_offset", c.calibration_offset, "V");
  key("u_min", c.u_min, "V");
  key("u_max", c.u_max, "V");
  t += "delay_samples = " + std::to_string(c.delay_samples) + "\n";
  t += "adc_bits = " + std::to_string(c.adc_bits) + "\n";
  key("adc_min", c.adc_min, "V"), key("adc_max", c.adc_max, "V");
  t += "dac_bits = " + std::to_string(c.dac_bits) + "\n";
  key("dac_min", c.dac_min, "V"), key("dac_max", c.dac_max, "V");
  const BallExperiment& e = m.experiment;
  t += "\n[experiment]\n";
  key("r0", e.r0, "m");
  std::string times = "step_times = [", levels = "step_levels = [";
  for (size_t k = 0; k < e.steps.size(); ++k) {
    std::snprintf(b, sizeof b, "%s%.17g", k ? ", " : "", e.steps[k][0]);
    times += b;
    std::snprintf(b, sizeof b, "%s%.17g", k ? ", " : "", e.steps[k][1]);
    levels += b;
  }
  t += times + "]  # s\n" + levels + "]  # m\n";
  key("multisine_amplitude", e.multisine_amplitude, "m");
  t += "multisine_count = " + std::to_string(e.multisine_count) + "\n";
  key("multisine_f_min", e.multisine_f_min, "Hz");
  key("multisine_f_max", e.multisine_f_max, "Hz");
  key("duration", e.duration, "s");
  return t;
}

}  // namespace maglev
