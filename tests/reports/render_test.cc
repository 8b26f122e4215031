// The report as a browser shows it: headless Chromium (Debian's `chromium`, installed by
// scripts/setup.sh) renders it; the screenshot is not blank and its plots add colour, and the
// DOM Chromium builds has every section and figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>

#include "png_image.h"
#include "report_fixtures.h"
#include "reports/report.h"
#include "test_support.h"

namespace maglev::reports {
namespace {

using maglev::testing::ReadFile;
using maglev::testing::TempDir;

constexpr int kWidth = 1200, kHeight = 9000;  // px: the whole fixture report

// Runs chromium headless with `action` ("--screenshot=F" or "--dump-dom"); stdout.
std::string Chromium(const TempDir& dir, const std::string& action, const std::string& html) {
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --hide-scrollbars "
      "--user-data-dir=" + dir.path() + "/profile --window-size=" + std::to_string(kWidth) + "," +
      std::to_string(kHeight) + " " + action + " file://" + html + " 2>/dev/null";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  return out;
}

struct PixelStats {
  double non_white = 0.0;  // fraction of pixels that are not (near) white
  size_t saturated = 0;    // pixels with max - min channel > 96: plot lines, markers, links
  size_t colours = 0;      // distinct colours (in 4-bit-per-channel bins)
};

PixelStats Stats(const maglev::testing::PngImage& img) {
  PixelStats s;
  std::vector<bool> seen(4096, false);
  size_t non_white = 0;
  const size_t n = size_t{img.width} * img.height;
  for (size_t p = 0; p < n; ++p) {
    const uint8_t* px = &img.pixels[p * static_cast<size_t>(img.channels)];
    const int lo = std::min({px[0], px[1], px[2]}), hi = std::max({px[0], px[1], px[2]});
    if (lo < 240) ++non_white;
    if (hi - lo > 96) ++s.saturated;
    seen[static_cast<size_t>((px[0] >> 4) << 8 | (px[1] >> 4) << 4 | (px[2] >> 4))] = true;
  }
  s.non_white = static_cast<double>(non_white) / static_cast<double>(n);
  s.colours = static_cast<size_t>(std::count(seen.begin(), seen.end(), true));
  return s;
}

TEST(Render, ChromiumShowsSectionsAndPlots) {
  // setup.sh installs chromium, so its absence is a failure, not a skip.
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0)
      << "chromium is not installed: run scripts/setup.sh (it installs Debian's chromium)";
  TempDir dir;
  ReportOptions o;
  o.results = testing::ReportFixtureResults(dir);
  o.out = dir.path() + "/report.html";
  o.progress = false;
  const ReportOutcome outcome = WriteReport(o);
  ASSERT_GT(outcome.figures, 0u);

  // The same document without its figures: the control for "the plots render".
  const std::string html = ReadFile(o.out);
  std::string bare;  // every <svg>...</svg> cut (a plain scan: std::regex recurses per character)
  for (size_t at = 0;;) {
    const size_t open = html.find("<svg", at);
    bare += html.substr(at, open == std::string::npos ? std::string::npos : open - at);
    if (open == std::string::npos) break;
    at = html.find("</svg>", open);
    at = at == std::string::npos ? html.size() : at + 6;
  }
  ASSERT_LT(bare.size(), html.size() / 2);
  std::ofstream(dir.path() + "/bare.html") << bare;

  Chromium(dir, "--screenshot=" + dir.path() + "/report.png", o.out);
  Chromium(dir, "--screenshot=" + dir.path() + "/bare.png", dir.path() + "/bare.html");
  const auto shot = maglev::testing::ReadPng(dir.path() + "/report.png");
  const auto control = maglev::testing::ReadPng(dir.path() + "/bare.png");
  EXPECT_EQ(shot.width, static_cast<uint32_t>(kWidth));  // the window size asked for
  EXPECT_EQ(shot.height, static_cast<uint32_t>(kHeight));
  const PixelStats with = Stats(shot), without = Stats(control);
  // Not blank: text, tables and plots cover some of the page, in many colours.
  EXPECT_GT(with.non_white, 0.01);
  EXPECT_GT(with.colours, 32u);
  // The plots draw anti-aliased curves in gnuplot's line colours: against the same page
  // without them (where only links and table cells are coloured), many more distinct colours
  // and a quarter more saturated pixels. Measured: 490 vs 135 colours, 24 198 vs 16 233 pixels.
  EXPECT_GT(with.colours, without.colours + 150) << with.colours << " vs " << without.colours;
  EXPECT_GT(static_cast<double>(with.saturated), 1.25 * static_cast<double>(without.saturated))
      << with.saturated << " vs " << without.saturated;

  // The DOM Chromium parsed: every section, and every figure as an SVG element with content.
  const std::string dom = Chromium(dir, "--dump-dom", o.out);
  for (const char* id : {"contents", "summary", "rig", "parameters", "traces", "goodness", "mz", "heights", "poles",
                         "verification"})
    EXPECT_NE(dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  size_t svgs = 0;
  for (size_t at = dom.find("<svg"); at != std::string::npos; at = dom.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, outcome.figures);

  // No plot is empty: each SVG draws a data curve (a path of at least 10 segments), at least
  // 3 point markers or an image (a heat map); gnuplot's frame and ticks are short paths.
  // (A plain scan, not std::regex: its recursive matcher overflows the stack on long paths.)
  size_t svg_index = 0;
  for (size_t at = dom.find("<svg"); at != std::string::npos; at = dom.find("<svg", at + 1), ++svg_index) {
    const std::string svg = dom.substr(at, dom.find("</svg>", at) - at);
    size_t longest = 0, markers = 0;
    for (size_t p = svg.find("<path"); p != std::string::npos; p = svg.find("<path", p + 1)) {
      const size_t tag_end = svg.find('>', p), d = svg.find(" d=", p);
      if (d == std::string::npos || d > tag_end || d + 4 >= svg.size()) continue;
      const size_t close = svg.find(svg[d + 3], d + 4);
      if (close == std::string::npos) continue;
      longest = std::max(longest, static_cast<size_t>(std::count(svg.begin() + static_cast<std::ptrdiff_t>(d + 4),
                                                                  svg.begin() + static_cast<std::ptrdiff_t>(close), 'L')));
    }
    for (size_t u = svg.find("<use"); u != std::string::npos; u = svg.find("<use", u + 1)) ++markers;
    const bool image = svg.find("<image") != std::string::npos;  // a heat map: gnuplot embeds its pixels
    EXPECT_TRUE(longest >= 10 || markers >= 3 || image)
        << "figure " << svg_index << ": longest path " << longest << " segments, " << markers << " markers";
  }
}

TEST(Render, PlanBarsShowEveryParametersColour) {
  // The plan section's bar chart as Chromium draws it: gnuplot fills the bars of parameter j
  // (1-based) in its line colour j at density 0.75 over white, so each of the 4 free
  // parameters' colours — 0.75 c + 0.25 white — must cover a visible area (at least 400 px:
  // one bar of ~40 x 10 px), and the same page without the figure must not have them.
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0) << "chromium is not installed: run scripts/setup.sh";
  TempDir dir;
  ReportOptions o;
  o.results = {testing::PlanFixtureResult(dir)};
  o.out = dir.path() + "/report.html";
  o.progress = false;
  WriteReport(o);
  // The page with only the plan section's figure, and without it (the control).
  std::string html = ReadFile(o.out);
  const size_t section = html.find("<section id=\"plan\">");
  ASSERT_NE(section, std::string::npos);
  const auto cut = [](std::string text, size_t from, size_t to) {
    for (size_t open = text.find("<svg", from); open != std::string::npos && open < to; open = text.find("<svg", from)) {
      const size_t close = text.find("</svg>", open) + 6;
      to -= close - open;
      text.erase(open, close - open);
    }
    return text;
  };
  html = cut(html, 0, section);  // the rig's M(z) and heights figures, which share the palette
  const size_t at = html.find("<section id=\"plan\">");
  std::ofstream(o.out) << html;
  std::ofstream(dir.path() + "/bare.html") << cut(html, at, html.size());
  Chromium(dir, "--screenshot=" + dir.path() + "/report.png", o.out);
  Chromium(dir, "--screenshot=" + dir.path() + "/bare.png", dir.path() + "/bare.html");
  // gnuplot's default line colours 1-4 (its "podo" set): purple, green, sky blue, orange.
  const int colours[4][3] = {{148, 0, 211}, {0, 158, 115}, {86, 180, 233}, {230, 159, 0}};
  const auto count = [&](const maglev::testing::PngImage& img, const int* c) {
    size_t n = 0;
    for (size_t p = 0; p < size_t{img.width} * img.height; ++p) {
      const uint8_t* px = &img.pixels[p * static_cast<size_t>(img.channels)];
      bool near = true;
      for (int k = 0; k < 3; ++k) near = near && std::abs(px[k] - (0.75 * c[k] + 0.25 * 255.0)) < 12.0;
      n += near;
    }
    return n;
  };
  const auto shot = maglev::testing::ReadPng(dir.path() + "/report.png");
  const auto bare = maglev::testing::ReadPng(dir.path() + "/bare.png");
  for (const auto& c : colours) {
    EXPECT_GE(count(shot, c), 400u) << c[0] << "," << c[1] << "," << c[2];
    EXPECT_LT(count(bare, c), 50u) << c[0] << "," << c[1] << "," << c[2];
  }
}

TEST(Render, TheFirstScreenHoldsTheSummary) {
  // In a 1200 x 900 px window (a laptop screen) the summary's heading, its first table (the
  // fitted values) and its first sentence lie above the fold: Chromium lays the page out and a
  // script added to a copy of the report writes their positions into the DOM it dumps.
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0) << "chromium is not installed: run scripts/setup.sh";
  TempDir dir;
  ReportOptions o;
  o.results = testing::ReportFixtureResults(dir);
  o.out = dir.path() + "/report.html";
  o.progress = false;
  WriteReport(o);
  std::string html = ReadFile(o.out);
  const std::string probe =
      "<script>window.addEventListener('load', () => { const s = document.getElementById('summary');"
      "const top = e => e ? Math.round(e.getBoundingClientRect().top) : -1;"
      "document.body.setAttribute('data-probe', [top(s.querySelector('h2')), top(s.querySelector('table')),"
      "top(s.querySelector('p')), window.innerHeight].join(',')); });</script>";
  html.insert(html.rfind("</body>"), probe);
  std::ofstream(dir.path() + "/probe.html") << html;
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
      "--user-data-dir=" + dir.path() + "/profile --window-size=1200,900 --dump-dom file://" + dir.path() +
      "/probe.html 2>/dev/null";
  std::string dom;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) dom.append(buf, n);
    pclose(pipe);
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-probe=\"(-?\\d+),(-?\\d+),(-?\\d+),(\\d+)\"")))
      << dom.substr(0, 2000);
  const int heading = std::stoi(m[1]), table = std::stoi(m[2]), sentence = std::stoi(m[3]), screen = std::stoi(m[4]);
  EXPECT_GT(screen, 0);
  EXPECT_GE(heading, 0);
  EXPECT_LT(heading, screen / 2) << "the summary heading is not near the top";
  EXPECT_GE(table, 0) << "the summary has no table of fitted values";
  EXPECT_LT(table, screen) << "the fitted values are below the first screen";
  EXPECT_GE(sentence, 0);
  EXPECT_LT(sentence, screen);
}

}  // namespace
}  // namespace maglev::reports
