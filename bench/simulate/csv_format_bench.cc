// Benchmark: writing the rows of a simulate trace (six doubles each: t, v, i1, i2, z, zdot of
// 10 s of the Table 1 ring at 5 kHz, 50 001 rows), beside the formatter it replaced.
//   former   FormatCsv before issue 33: snprintf("%.17g") per cell into an ostringstream;
//   string   AppendCsvRow (io/csv_writer.h): std::to_chars, shortest round trip, into a string;
//   file     CsvWriter: the same rows streamed into an atomic temporary and renamed (the disk's
//            page cache, as `maglev simulate --out` writes them).
// Each best of 7, as microseconds per row and rows per second; also checks that every cell of
// the new text reads back to the same double. Usage: csv_format_bench MODEL.toml OUT_DIR
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "io/csv_writer.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"

namespace {

using namespace maglev;

template <class F>
double Best(int repeats, F&& f) {
  double best = 1e30;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: csv_format_bench MODEL.toml OUT_DIR\n");
    return 2;
  }
  RingModel model = LoadRingModel(argv[1]);
  model.supply.V_rms = 120.0;
  RingSimulationOptions o;
  o.duration = 10.0;
  o.ode.rtol = 1e-9;
  o.ode.atol = {1e-10};
  o.keep_trace = false;
  std::vector<double> rows;
  SimulateRing(model, o, nullptr, [&](const RingSample& s) {
    rows.insert(rows.end(), {s.t, s.v, s.i1, s.i2, s.z, s.zdot});
  });
  const size_t n = rows.size() / 6;

  std::string former_text, text;
  const double former = Best(7, [&] {
    std::ostringstream out;
    char buf[64];
    for (size_t r = 0; r < n; ++r) {
      for (size_t c = 0; c < 6; ++c) {
        out << (c ? "," : "");
        std::snprintf(buf, sizeof buf, "%.17g", rows[6 * r + c]);
        out << buf;
      }
      out << "\n";
    }
    former_text = out.str();
  });
  const double string = Best(7, [&] {
    text.clear();
    for (size_t r = 0; r < n; ++r) AppendCsvRow(text, &rows[6 * r], 6);
  });
  const std::string path = std::string(argv[2]) + "/csv_format_bench.csv";
  const double file = Best(7, [&] {
    CsvWriter writer(path, {"t", "v", "i1", "i2", "z", "zdot"});
    for (size_t r = 0; r < n; ++r) writer.Row(&rows[6 * r]);
    writer.Commit();
  });
  std::remove(path.c_str());

  // Every cell read back: the same double.
  const char* p = text.c_str();
  for (double v : rows) {
    char* end = nullptr;
    const double back = std::strtod(p, &end);
    if (std::memcmp(&back, &v, sizeof v) != 0) {
      std::fprintf(stderr, "csv_format_bench: a cell does not read back: %.17g\n", v);
      return 1;
    }
    p = end + 1;
  }
  std::printf("rows %zu\n", n);
  for (const auto& [name, seconds, bytes] :
       {std::tuple{"former", former, former_text.size()}, {"string", string, text.size()}, {"file", file, text.size()}})
    std::printf("%s_us_per_row %.3f\n%s_rows_per_second %.0f\n%s_bytes_per_row %.1f\n", name,
                seconds / static_cast<double>(n) * 1e6, name, static_cast<double>(n) / seconds, name,
                static_cast<double>(bytes) / static_cast<double>(n));
  return 0;
}
