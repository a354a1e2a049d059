// The command-line parsing every tool's main shares, so the three report a bad command
// line the same way. Header-only: only the tools link Boost.Program_options.
#pragma once
#include <boost/program_options.hpp>
#include <cstdio>

namespace pack {

/// Parses argv against `options` into `vm` (positional arguments as `positional` says;
/// an empty description refuses them). On a bad command line prints
/// "<tool>: <what Boost says> (see --help)" to stderr and returns false: the tool then
/// exits with kExitUsage.
inline bool parse_tool_options(const char* tool, int argc, char** argv,
                               const boost::program_options::options_description& options,
                               const boost::program_options::positional_options_description& positional,
                               boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), vm);
    po::notify(vm);
    return true;
  } catch (const po::error& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", tool, e.what());
    return false;
  }
}

}  // namespace pack
