// A program that never exits must fail the run (the wrapper's timeout).
int main() {
  volatile unsigned spins = 0;
  for (;;) {
    spins = spins + 1;
  }
}
