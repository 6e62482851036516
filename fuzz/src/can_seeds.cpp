// Writes seed inputs for the CAN fuzz targets from a real exchange: the
// simulator as a CAN robot (sim::can_robot) and the controller's link
// (can::robot) on two fake ports, frames shuttled between them in
// lock-step, 100 ms per cycle, the controller driving a scripted pattern.
//   can_seeds OUT_DIR   writes OUT_DIR/{can_link,can_frames,can_robot}/*
// Run by fuzz/tools/make_corpus.py; the seeds are checked in.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "can_record.hpp"
#include "fakes/fake_hal.hpp"
#include "rprime/can/robot.hpp"
#include "rprime/sim/can_robot.hpp"
#include "rprime/sim/simulator.hpp"
#include "sim_room.hpp"

namespace {

using namespace rprime;

void put_record(std::vector<std::uint8_t>& out, const hal::can_frame& f) {
  out.push_back(static_cast<std::uint8_t>((f.extended ? 1 : 0) | (f.error ? 2 : 0)));
  out.push_back(static_cast<std::uint8_t>(f.id & 0xFF));
  out.push_back(static_cast<std::uint8_t>((f.id >> 8) & 0xFF));
  out.push_back(f.dlc);
  for (const std::uint8_t b : f.data) out.push_back(b);
}

void write(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                           static_cast<std::streamsize>(bytes.size()));
}

// `cycles` lock-step cycles; the controller drives forward, then turns.
// link_script: the robot's frames per cycle as the can_link script (one
// bytes record + a 100 ms advance, and a set_velocity action per cycle);
// frames: every frame on the bus, both directions, as records.
// robot_script: the controller's frames per cycle as the can_robot script
// (mode byte 1 = lock-step, one bytes record + a 100 ms advance per cycle).
void exchange(int cycles, bool drop_some, std::vector<std::uint8_t>& link_script, std::vector<std::uint8_t>& frames,
              std::vector<std::uint8_t>& robot_script) {
  robot_script.assign(1, 1);
  fakes::manual_clock clock(1000);
  fakes::fake_can_port robot_port, ctl_port;
  sim::simulator s(fuzz::walled_room("seed-room", 5000, 3000), sim::robot_config{}, 5);
  (void)s.set_pose(1500, 1500, 0);
  sim::can_robot_config rc;
  rc.pacing = sim::can_pacing::lockstep;
  sim::can_robot robot(s, robot_port, clock, rc);
  can::robot link(ctl_port, clock);
  (void)robot.start();
  std::size_t n = 0;  // robot frames so far (drop_some drops every 11th)
  for (int k = 0; k < cycles; ++k) {
    std::vector<std::uint8_t> chunk;
    for (const hal::can_frame& f : robot_port.sent) {
      put_record(frames, f);
      if (!(drop_some && (n++ % 11) == 3)) {
        ctl_port.incoming.push_back(f);
        if (chunk.size() + fuzz::can_record_size <= 128) put_record(chunk, f);
      }
    }
    robot_port.sent.clear();
    if (!chunk.empty()) {
      link_script.push_back(static_cast<std::uint8_t>(chunk.size() - 1));
      link_script.insert(link_script.end(), chunk.begin(), chunk.end());
    }
    (void)link.receive();
    const std::int16_t v = k < cycles / 2 ? 250 : 0;
    const std::int16_t w = k < cycles / 2 ? 0 : 60;
    link_script.push_back(0xF0);  // set_velocity(v, w)
    for (const std::int16_t x : {v, w}) {
      link_script.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(x) & 0xFF));
      link_script.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(x) >> 8));
    }
    (void)link.motor().set_velocity({v, w});
    if (k % 5 == 4) link_script.push_back(0xF3);  // read the sonars and the bumper
    std::vector<std::uint8_t> to_robot;
    for (const hal::can_frame& f : ctl_port.sent) {
      put_record(frames, f);
      robot_port.incoming.push_back(f);
      if (to_robot.size() + fuzz::can_record_size <= 128) put_record(to_robot, f);
    }
    if (!to_robot.empty()) {
      robot_script.push_back(static_cast<std::uint8_t>(to_robot.size() - 1));
      robot_script.insert(robot_script.end(), to_robot.begin(), to_robot.end());
    }
    robot_script.push_back(0x93);  // +100 ms
    ctl_port.sent.clear();
    clock.advance(100);
    link_script.push_back(0x93);  // +100 ms
    (void)robot.poll(0);
    if (robot.cycle_due()) (void)robot.step_and_publish();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: can_seeds OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  std::vector<std::uint8_t> script, frames, robot;
  exchange(12, false, script, frames, robot);
  write(out / "can_link" / "lockstep-12-cycles", script);
  write(out / "can_frames" / "bus-12-cycles", frames);
  write(out / "can_robot" / "lockstep-12-cycles", robot);
  script.clear();
  frames.clear();
  exchange(8, true, script, frames, robot);
  // The controller goes quiet: 700 ms without a motor_cmd (the watchdog).
  robot.insert(robot.end(), {0xB0, 0xB0, 0xB0});
  write(out / "can_robot" / "then-silence", robot);
  // The link goes quiet: 400 ms of silence, then a read (link lost).
  script.insert(script.end(), {0xB0, 0xB0, 0xF3});
  write(out / "can_link" / "drops-then-silence", script);
  write(out / "can_frames" / "bus-8-cycles", frames);
  std::printf("can_seeds: wrote %s/can_link and %s/can_frames\n", argv[1], argv[1]);
  return 0;
}
