#include <iostream>

#include "pm/msl/lut_tool.hpp"

int main(int argc, char** argv) { return pm::msl::runLutTool(argc, argv, std::cout, std::cerr); }
