// Positive control: passes only if arguments with spaces and '%' reach the
// target intact (the bare-metal wrapper %-encodes them for semihosting).
#include <cstring>

int main(int argc, char** argv) {
  if (argc != 3) return 10 + argc;
  if (std::strcmp(argv[1], "two words") != 0) return 20;
  if (std::strcmp(argv[2], "100%[x],y") != 0) return 21;
  return 0;
}
