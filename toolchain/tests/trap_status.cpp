// main's non-zero status must become the emulator's exit status.
int main() { return 3; }
