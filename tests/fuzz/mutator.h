// Seeded mutations of a text input file, the kinds a tester makes by hand: byte flips, deleted
// or duplicated lines, a number replaced by an extreme value (1e308, -0, nan, inf, a huge
// exponent), truncation, a renamed key or header, a changed separator. Deterministic: the
// same text and seed give the same mutation on every machine.
#pragma once

#include <cstdint>
#include <string>

namespace maglev::fuzz {

struct Mutation {
  std::string text;         // the mutated file
  std::string description;  // what was done, e.g. "line 7: number '0.5' -> 'nan'"
};

// One to three mutations of `text`, chosen by `seed`.
Mutation Mutate(const std::string& text, uint64_t seed);

// Mutations per input kind: MAGLEV_FUZZ_MUTATIONS if set (longer runs by hand), else `fallback`.
int MutationCount(int fallback);
// First seed: MAGLEV_FUZZ_SEED if set (to replay one failure), else `fallback`.
uint64_t FirstSeed(uint64_t fallback);

}  // namespace maglev::fuzz
