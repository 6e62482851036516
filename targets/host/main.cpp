// rprime: train, evaluate and run R'-learning collision avoidance.
#include <iostream>

#include "rprime/host/cli.hpp"

int main(int argc, char** argv) { return rprime::host::run_cli(argc, argv, std::cout, std::cerr); }
