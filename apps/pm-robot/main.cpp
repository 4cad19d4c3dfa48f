#include <iostream>

#include "pm/buildinfo/buildinfo.hpp"
#include "pm/robot/tool.hpp"

int main(int argc, char** argv) {
  if (pm::buildinfo::isVersionRequest(argc, argv)) {
    std::cout << pm::buildinfo::versionText("pm-robot");
    return 0;
  }
  return pm::robot::runRobotTool(argc, argv);
}
