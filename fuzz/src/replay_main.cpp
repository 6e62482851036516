// A main() for the fuzz targets without libFuzzer (GCC builds, the normal
// test suite): runs LLVMFuzzerTestOneInput once on every file named, or on
// every file of every directory named (sorted), so the seed corpora and the
// saved crash inputs replay as ctest tests under ASan + UBSan too.
//   <target>_replay FILE|DIR...
// Exit status: 0 when every input ran (a broken invariant aborts), 2 when
// an argument cannot be read.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);  // NOLINT(readability-identifier-naming): libFuzzer's name

namespace {

bool run_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    if (std::filesystem::is_directory(arg, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(arg, ec)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(arg);
    }
    for (const auto& f : files) {
      if (!run_file(f)) {
        std::fprintf(stderr, "replay: cannot read %s\n", f.string().c_str());
        return 2;
      }
      ++inputs;
    }
  }
  std::printf("replay: %zu inputs ran\n", inputs);
  return 0;
}
