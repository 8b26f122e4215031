#!/usr/bin/env python3
"""Writes the first 850 rows of switch_on_120V.csv in each CSV dialect maglev reads
(docs/file_formats.md, "Traces"): canonical.csv, and the same samples as a European
spreadsheet, a tab-separated DAQ export, a header with units and other case, and headers that
need --columns. tests/common/trace_reader_test.cc reads each back to canonical.csv's trace.
Run from anywhere: python3 make_dialects.py"""
import os

here = os.path.dirname(os.path.abspath(__file__))
source = os.path.join(here, "..", "switch_on_120V.csv")
rows = [l.strip().split(",") for l in open(source) if l.strip() and not l.startswith("#")]
header, data = rows[0], rows[1:851]
assert header == ["t", "v", "i1", "z"], header


def write(name, head, convert, sep=",", eol="\n", comment=None):
    with open(os.path.join(here, name), "w", newline="") as f:
        if comment:
            f.write("# " + comment + eol)
        f.write(sep.join(head) + eol)
        for r in data:
            f.write(sep.join(convert(r)) + eol)


def scaled(cell, factor):
    return "" if cell == "" else repr(float(cell) * factor)


write("canonical.csv", header, lambda r: r)
write("semicolon_decimal_comma.csv", header, lambda r: [c.replace(".", ",") for c in r], sep=";",
      comment="maglev identify ... --decimal-comma")
write("tab.csv", ["T", "V", "I1", "Z"], lambda r: r[:3] + [r[3] if r[3] else "NaN"], sep="\t",
      eol="\r\n", comment="a DAQ export: tab separated, CRLF, NaN for a missing camera frame, names in capitals")
write("units.csv", ['"t [ms]"', "v", "i1 (mA)", "z [mm]"],
      lambda r: [scaled(r[0], 1e3), r[1], scaled(r[2], 1e3), scaled(r[3], 1e3) or "-"],
      comment="units in the header, converted to SI")
write("mapped.csv", ["Zeit", "Spannung", "I_coil", "hoehe"],
      lambda r: [scaled(r[0], 1e3), r[1], r[2], scaled(r[3], 1e3) or "NA"],
      comment="maglev identify ... --columns t=Zeit:ms,v=Spannung,i1=I_coil,z=hoehe:mm")
