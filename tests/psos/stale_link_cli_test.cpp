// The rprime program refuses a stale --serial link (a symlink older than the
// pty it names now) with a message saying so, before driving anything.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "rprime/host/cli.hpp"
#include "rprime/posix/serial_port.hpp"

using namespace rprime;

TEST_CASE("rprime train --serial refuses a stale link and says why", "[psos][cli]") {
  posix::pty_pair other;  // got the number the link's dead maker had
  REQUIRE(other.open() == core::status::ok);
  char tmpl[] = "/tmp/rprime-stale-cli-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  const std::string link = dir + "/pioneer";
  REQUIRE(::symlink(other.slave_path().c_str(), link.c_str()) == 0);
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const timespec hour_ago[2] = {{now.tv_sec - 3600, 0}, {now.tv_sec - 3600, 0}};
  REQUIRE(::utimensat(AT_FDCWD, link.c_str(), hour_ago, AT_SYMLINK_NOFOLLOW) == 0);

  const std::string out_dir = dir + "/out";
  const std::vector<const char*> argv = {"rprime", "train", "--serial", link.c_str(), "--out", out_dir.c_str()};
  std::ostringstream out, err;
  const int code = host::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  CHECK(code != 0);
  CHECK_THAT(err.str(), Catch::Contains("--serial " + link + ": stale link: " + link + " -> " + other.slave_path() +
                                        " was made before that terminal existed"));
  std::uint8_t b[16];
  CHECK(other.read(b, sizeof b).value() == 0);  // no PSOS SYNC0 reached it
  (void)std::system(("rm -rf '" + dir + "'").c_str());
}
