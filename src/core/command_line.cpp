#include "core/command_line.h"

namespace pack {

std::string command_line(int argc, char** argv) {
  // Appended piecewise: "a" + std::string(b) trips a GCC 12 -Wrestrict false positive.
  std::string s;
  for (int k = 0; k < argc; ++k) {
    if (k) s += ' ';
    s += argv[k];
  }
  return s;
}

}  // namespace pack
