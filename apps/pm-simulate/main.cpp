// pm-simulate SCENARIO ...: one subcommand per simulator library.
#include <cstring>
#include <iostream>

#include "pm/sim_robvigil/simulate.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "robvigil") == 0) {
    return pm::sim_robvigil::runRobvigilTool(argc - 1, argv + 1, std::cout, std::cerr);
  }
  std::cerr << "usage: pm-simulate robvigil --map MAP.bt --out DIR [options]   (--help per scenario)\n";
  return 2;
}
