#!/usr/bin/env python3
"""Writes the example files of docs/file_formats.md ("Traces as labs write them"): one closed-loop
log of the ball levitator at 100 Hz (every 10th row of ../ball_levitator/traces/step.csv:
t, r, y, u, i) in each text dialect maglev reads, and a ring experiment split into a DAQ file
and a camera file on another clock. The .mat files come from the libmatio generator
(tests/common/mat_dialects.cc: build/tests/maglev_make_mat_dialects datasets/dialects).
tests/common/dialects_test.cc reads each back to canonical.csv's trace to 1e-12.
Run from anywhere: /usr/bin/python3 make_dialects.py"""
import os

here = os.path.dirname(os.path.abspath(__file__))
step = os.path.join(here, "..", "ball_levitator", "traces", "step.csv")
rows = [l.strip().split(",") for l in open(step) if l.strip() and not l.startswith("#")]
header, data = rows[0], rows[1::10]
assert header == ["t", "r", "y", "u", "i"], header
data = [[float(c) for c in r] for r in data]


def text(x):
    return repr(x)


def grouped(x, sep, decimal):
    """x with its integer digits grouped by threes with `sep` and `decimal` as the mark."""
    s = repr(x)
    if "e" in s or "E" in s:
        return s.replace(".", decimal)
    sign = "-" if s.startswith("-") else ""
    s = s.lstrip("-")
    whole, _, frac = s.partition(".")
    groups = []
    while len(whole) > 3:
        groups.insert(0, whole[-3:])
        whole = whole[:-3]
    groups.insert(0, whole)
    return sign + sep.join(groups) + decimal + (frac or "0")


def write(name, lines, encoding="utf-8", eol="\n"):
    with open(os.path.join(here, name), "w", encoding=encoding, newline="") as f:
        for l in lines:
            f.write(l + eol)


def table(head, convert, sep=","):
    return ([sep.join(head)] if head else []) + [sep.join(convert(r)) for r in data]


write("canonical.csv", ["# the ball levitator's step log at 100 Hz (every 10th row of ball_levitator/traces/step.csv)"] +
      table(header, lambda r: [text(x) for x in r]))

# A headerless closed-loop log as labs publish them: tab-separated, '%' comments in Latin-1.
write("headerless_latin1_100hz.txt",
      ["% Magnetschwebe-Versuch, Regelkreis geschlossen, Abtastrate 100 Hz",
       "% Spalten: Zeit [s], Sollwert [m], Sensorspannung [V], Stellgröße [V], Spulenstrom [A]",
       "% Sensor: Hall-Sonde, Auflösung 0,5 µm bei 20 °C"] + table(None, lambda r: [text(x) for x in r], "\t"),
      encoding="latin-1")

# An Excel export: a units row under the header, other names.
write("units_row.csv", table(["Time", "Reference", "Sensor", "Control", "Current"],
                             lambda r: [text(r[0]), text(r[1] * 1e3), text(r[2]), text(r[3]), text(r[4] * 1e3)])[:1] +
      ["s,mm,V,V,mA"] +
      table(None, lambda r: [text(r[0]), text(r[1] * 1e3), text(r[2]), text(r[3]), text(r[4] * 1e3)]))

# A date-time clock (ISO 8601 with a zone), to ms.
write("iso_time.csv", table(["timestamp", "r", "y", "u", "i"], lambda r: [
    "2026-03-01T10:%02d:%06.3f+01:00" % (int(round(r[0] * 1000)) // 60000, (int(round(r[0] * 1000)) % 60000) / 1000.0)] +
    [text(x) for x in r[1:]]))

# Microseconds under a name that says so.
write("time_us.csv", table(["time_us", "r", "y", "u", "i"], lambda r: [repr(round(r[0] * 1e6))] + [text(x) for x in r[1:]]))

# Thousands separators: English (1,234.5) in a semicolon file, European (1.234,5) with --decimal-comma.
scales = [1e3, 1e3, 1e3, 1e3, 1e3]
write("thousands.csv", table(["t [ms]", "r [um]", "y [mV]", "u [mV]", "i [mA]"],
                             lambda r: [grouped(x * f, ",", ".") for x, f in zip(r, [1e3, 1e6, 1e3, 1e3, 1e3])], ";"))
write("european.csv", table(["t [ms]", "r [um]", "y [mV]", "u [mV]", "i [mA]"],
                            lambda r: [grouped(x * f, ".", ",") for x, f in zip(r, [1e3, 1e6, 1e3, 1e3, 1e3])], ";"))

# Trailing empty columns of a spreadsheet.
write("trailing_empty.csv", table(header + ["", "", ""], lambda r: [text(x) for x in r] + ["", "", ""]))

# A header with its unit in parentheses, mapped by --columns "t=Time (ms):ms".
write("paren_header.csv", table(["Time (ms)", "r", "y", "u", "i"], lambda r: [text(r[0] * 1e3)] + [text(x) for x in r[1:]]))

# UTF-16 with its byte-order mark (Excel's "Unicode text"), tab-separated.
with open(os.path.join(here, "utf16.txt"), "wb") as f:
    f.write(("\ufeff" + "\r\n".join(table(header, lambda r: [text(x) for x in r], "\t")) + "\r\n").encode("utf-16-le"))


# LabVIEW measurement files: one segment with X_Value; two segments (a repeated run) without.
def lvm_header(x_columns):
    return ["LabVIEW Measurement\t", "Writer_Version\t2", "Reader_Version\t2", "Separator\tTab",
            "Decimal_Separator\t.", "Multi_Headings\tNo", "X_Columns\t" + x_columns, "Time_Pref\tRelative",
            "Operator\tlab", "Date\t2026/03/01", "Time\t10:00:00.000", "***End_of_Header***\t", ""]


def lvm_segment(with_x):
    head = ["Channels\t4\t\t\t", "Samples\t%d\t%d\t%d\t%d" % ((len(data),) * 4),
            "Date\t2026/03/01\t2026/03/01\t2026/03/01\t2026/03/01",
            "Y_Unit_Label\tm\tV\tV\tA", "X_Dimension\tTime\tTime\tTime\tTime",
            "X0\t0.0000000000000000E+0\t0.0000000000000000E+0\t0.0000000000000000E+0\t0.0000000000000000E+0",
            "Delta_X\t0.010000\t0.010000\t0.010000\t0.010000", "***End_of_Header***\t"]
    names = ("X_Value\t" if with_x else "") + "Reference\tSensor\tControl\tCurrent\tComment"
    return head + [names] + ["\t".join(([text(r[0])] if with_x else []) + [text(x) for x in r[1:]]) for r in data]


write("labview.lvm", lvm_header("One") + lvm_segment(True), eol="\r\n")
write("labview_segments.lvm", lvm_header("No") + lvm_segment(False) + [""] + lvm_segment(False), eol="\r\n")

# One ring experiment in two files, each with its own clock: the DAQ (t, v, i1 at 5 kHz) and a
# camera (z at every 5th row) whose clock reads 0.3 s more (it started 0.3 s before the DAQ).
ring = os.path.join(here, "..", "thomson_ring", "traces", "dialects", "canonical.csv")
rrows = [l.strip().split(",") for l in open(ring) if l.strip() and not l.startswith("#")]
assert rrows[0] == ["t", "v", "i1", "z"], rrows[0]
rdata = rrows[1:]
write("ring_daq.csv", ["t,v,i1"] + [",".join(r[:3]) for r in rdata])
write("ring_camera.csv", ["t,z"] + ["%s,%s" % (repr(float(r[0]) + 0.3), r[3]) for r in rdata if r[3] != ""])
