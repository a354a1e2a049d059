// The command line as one string, for the '# command:' header of output files.
#pragma once
#include <string>

namespace pack {

/// argv[0] .. argv[argc-1] joined by single spaces.
std::string command_line(int argc, char** argv);

}  // namespace pack
