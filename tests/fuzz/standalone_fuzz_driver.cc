// A stand-in for libFuzzer's driver where Clang's libFuzzer is not used (GCC builds): runs every
// file of the corpus through LLVMFuzzerTestOneInput, then seeded mutations of them
// (fuzz/mutator.h) until the time is up. Coverage-blind, so it finds less than libFuzzer per
// hour, but runs with any compiler and under the sanitizers of MAGLEV_SANITIZE.
//   maglev_fuzz_<format> [-max_total_time=SECONDS] [-seed=N] CORPUS_DIR_OR_FILE...
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "fuzz/mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

void RunOne(const std::string& text) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  uint64_t seed = 1;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("-max_total_time=", 0) == 0)
      seconds = std::atof(arg.c_str() + 16);
    else if (arg.rfind("-seed=", 0) == 0)
      seed = std::strtoull(arg.c_str() + 6, nullptr, 10);
    else if (std::filesystem::is_directory(arg))
      for (const auto& e : std::filesystem::directory_iterator(arg)) {
        if (e.is_regular_file()) corpus.push_back(e.path().string());
      }
    else if (std::filesystem::is_regular_file(arg))
      corpus.push_back(arg);
    else {
      std::cerr << "usage: " << argv[0] << " [-max_total_time=SECONDS] [-seed=N] CORPUS_DIR_OR_FILE...\n";
      return 2;
    }
  }
  std::vector<std::string> texts;
  for (const std::string& f : corpus) {
    std::ifstream in(f, std::ios::binary);
    texts.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    RunOne(texts.back());
  }
  if (texts.empty()) texts.emplace_back();
  std::cerr << "ran " << corpus.size() << " corpus files; mutating for " << seconds << " s from seed " << seed << "\n";
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  uint64_t runs = 0;
  for (; std::chrono::steady_clock::now() < end; ++runs, ++seed) {
    // A mutation of a mutation now and then, so that errors need not be one edit away.
    std::string text = texts[seed % texts.size()];
    for (uint64_t depth = 1 + seed % 3, k = 0; k < depth; ++k) text = maglev::fuzz::Mutate(text, seed * 7 + k).text;
    RunOne(text);
  }
  std::cerr << "done: " << runs << " mutated inputs, no finding (next seed " << seed << ")\n";
  return 0;
}
