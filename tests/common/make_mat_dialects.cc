// maglev_make_mat_dialects DIR: writes the .mat examples of datasets/dialects into DIR from
// DIR/canonical.csv (tests/common/mat_dialects.h). Run from the source tree:
//   build/tests/common/maglev_make_mat_dialects datasets/dialects
#include <exception>
#include <iostream>

#include "common/mat_dialects.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: maglev_make_mat_dialects DIR (holding canonical.csv)\n";
    return 2;
  }
  try {
    for (const std::string& path : maglev::testing::WriteMatDialects(std::string(argv[1]) + "/canonical.csv", argv[1]))
      std::cout << "wrote " << path << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
