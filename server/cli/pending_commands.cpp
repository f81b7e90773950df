// Commands whose owners have not landed yet; each owner deletes its entry when its
// command lands, and this file goes when it is empty.
#include <iostream>

#include "cli/commands.hpp"

namespace porodem::cli {
namespace {
int not_yet(const char* name) {
  std::cerr << "porodem " << name << ": not available in this build yet\n";
  return 2;
}
}  // namespace
int permeability_command(const Args&) { return not_yet("permeability"); }
int eos_command(const Args&) { return not_yet("eos"); }
}  // namespace porodem::cli
