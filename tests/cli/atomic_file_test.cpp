#include <catch2/catch.hpp>

#include <dirent.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "rprime/posix/files.hpp"

using rprime::posix::read_file;
using rprime::posix::write_file_atomic;

namespace {

struct temp_dir {
  std::string path;
  temp_dir() {
    char tmpl[] = "/tmp/rprime_cli_test_XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    REQUIRE(p != nullptr);
    path = p;
  }
  ~temp_dir() { std::system(("rm -rf '" + path + "'").c_str()); }
  temp_dir(const temp_dir&) = delete;  // would remove the directory twice
  temp_dir& operator=(const temp_dir&) = delete;
  [[nodiscard]] std::size_t entries() const {
    std::size_t n = 0;
    DIR* d = ::opendir(path.c_str());
    while (dirent* e = ::readdir(d)) n += (e->d_name[0] != '.') ? 1 : 0;
    ::closedir(d);
    return n;
  }
};

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST_CASE("write_file_atomic writes, replaces and leaves no temporary file") {
  temp_dir dir;
  const std::string file = dir.path + "/table.rpt";
  REQUIRE(write_file_atomic(file, bytes("first")).ok());
  REQUIRE(write_file_atomic(file, bytes("second version")).ok());
  const auto got = read_file(file);
  REQUIRE(got.ok());
  CHECK(got.value() == bytes("second version"));
  CHECK(dir.entries() == 1);
}

TEST_CASE("a crashed save's temporary file never replaces the good table") {
  temp_dir dir;
  const std::string file = dir.path + "/table.rpt";
  REQUIRE(write_file_atomic(file, bytes("good table")).ok());
  // A crash between write and rename leaves "<name>.tmp.<pid>.<n>" behind.
  {
    std::ofstream crashed(file + ".tmp.99999.0", std::ios::binary);
    crashed << "half-writ";
  }
  const auto good = read_file(file);
  REQUIRE(good.ok());
  CHECK(good.value() == bytes("good table"));
  // The next save still succeeds and is complete.
  REQUIRE(write_file_atomic(file, bytes("newer table")).ok());
  const auto newer = read_file(file);
  REQUIRE(newer.ok());
  CHECK(newer.value() == bytes("newer table"));
}

TEST_CASE("a failed save names the file and keeps the old one") {
  temp_dir dir;
  const std::string file = dir.path + "/table.rpt";
  REQUIRE(write_file_atomic(file, bytes("good")).ok());
  // Renaming onto a non-empty directory fails after the data was written.
  const std::string blocker = dir.path + "/blocked";
  REQUIRE(std::system(("mkdir -p '" + blocker + "/x'").c_str()) == 0);
  const auto s = write_file_atomic(blocker, bytes("new"));
  CHECK_FALSE(s.ok());
  CHECK(s.error().message.find(blocker) != std::string::npos);
  CHECK(dir.entries() == 2);  // table.rpt and blocked/, no stray temporary

  const auto missing = write_file_atomic(dir.path + "/no/such/dir/t.rpt", bytes("x"));
  CHECK_FALSE(missing.ok());
  CHECK(missing.error().message.find("no/such/dir") != std::string::npos);
}

TEST_CASE("read_file refuses missing, non-regular and oversized files by name") {
  temp_dir dir;
  const auto missing = read_file(dir.path + "/absent.rpt");
  CHECK_FALSE(missing.ok());
  CHECK(missing.error().message.find("absent.rpt") != std::string::npos);
  CHECK_FALSE(read_file(dir.path).ok());
  REQUIRE(write_file_atomic(dir.path + "/big", std::vector<std::uint8_t>(100, 1)).ok());
  const auto big = read_file(dir.path + "/big", 99);
  CHECK_FALSE(big.ok());
  CHECK(big.error().message.find("too large") != std::string::npos);
}
