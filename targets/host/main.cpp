// rprime: train, evaluate and run R'-learning collision avoidance.
#include <exception>
#include <iostream>
#include <new>

#include "rprime/host/cli.hpp"

// Running out of memory (e.g. a huge .map world) or any exception nothing
// else handled ends the program with a message and exit status 1, not
// std::terminate. The links' destructors have stopped the robot by then,
// and the commands make every output's text before writing any, so no
// file is left half-written.
int main(int argc, char** argv) {
  try {
    return rprime::host::run_cli(argc, argv, std::cout, std::cerr);
  } catch (const std::bad_alloc&) {
    std::cerr << "rprime: out of memory: the world (or the run) needs more memory than this machine gives it; "
                 "no output was half-written. Try a smaller .map (docs/WORLDS.md: memory per wall)\n";
  } catch (const std::exception& e) {
    std::cerr << "rprime: " << e.what() << "\n";
  }
  return 1;
}
