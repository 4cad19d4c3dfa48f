#include "pm/robot/tool.hpp"

int main(int argc, char** argv) { return pm::robot::runRobotTool(argc, argv); }
