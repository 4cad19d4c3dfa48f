// pm-simulate SCENARIO ...: simulated logs with ground truth. Each scenario is one
// library's tool function.
#include <cstring>
#include <iostream>

#include "pm/sim_msl/tool.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "msl") == 0) {
    return pm::sim_msl::runSimulateMslTool(argc - 1, argv + 1, std::cout, std::cerr);
  }
  std::cerr << "usage: pm-simulate msl --field FIELD.ini --out DIR [--seconds S] [--seed K]\n"
               "       (pm-simulate msl --help for more)\n";
  return 2;
}
