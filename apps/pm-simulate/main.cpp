// pm-simulate SCENARIO ...: simulated logs with ground truth, one subcommand per
// simulator library (docs/msl.md, docs/robvigil.md).
#include <cstring>
#include <iostream>

#include "pm/buildinfo/buildinfo.hpp"
#include "pm/sim_msl/tool.hpp"
#include "pm/sim_robvigil/simulate.hpp"

int main(int argc, char** argv) {
  if (pm::buildinfo::isVersionRequest(argc, argv)) {
    std::cout << pm::buildinfo::versionText("pm-simulate");
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "msl") == 0) {
    return pm::sim_msl::runSimulateMslTool(argc - 1, argv + 1, std::cout, std::cerr);
  }
  if (argc >= 2 && std::strcmp(argv[1], "robvigil") == 0) {
    return pm::sim_robvigil::runRobvigilTool(argc - 1, argv + 1, std::cout, std::cerr);
  }
  std::cerr << "usage: pm-simulate msl --field FIELD.ini --out DIR [--seconds S] [--seed K]\n"
               "       pm-simulate robvigil --map MAP.bt --out DIR [options]\n"
               "       (pm-simulate SCENARIO --help for more; pm-simulate --version)\n";
  return 2;
}
