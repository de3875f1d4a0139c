// servoscope-corridor: the seed paper's corridor, closed (docs/corridor.md).
//
// The corridor firmware (firmware/corridor.c built with -DCORRIDOR_LIVE, or
// firmware/corridor_dynamixel.c for the AX-12A on its bus) runs under
// libsimavr. Every physics step (1 ms by default) the loop puts
// the six distances the world gives at the robot's pose on the ADC pins the
// firmware reads; the firmware's servo pulses drive the horn model (the
// spec's [servo] table); the horn's angle steers the robot by the kinematic
// bicycle model. With a [dynamixel] spec the bytes the USART sends are
// decoded as Protocol 1.0 packets instead, and each Goal Position write
// drives the horn model at the AX-12A's speed in force. One VCD holds it
// all: the servo pin OC1A (or the USART's data register UDR0, at every
// write) and PORTD (the state) as simavr's own trace names them, and, as
// real variables in the scope `robot`, the pose, the distances, the horn
// and the steering.
//
// The firmware is real and really runs; the robot is not. Its motion and
// the horn's angle are the models' predictions, and the VCD says so.
// Deterministic: one world, one firmware, one VCD, byte for byte (no
// wall-clock time, no randomness, the steps on the CPU's cycle count).
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

extern "C" {
#include "avr_adc.h"
#include "avr_extint.h"
#include "avr_ioport.h"
#include "avr_uart.h"
#include "sim_avr.h"
#include "sim_elf.h"
#include "sim_io.h"
}

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/base/units.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/check/world_file.hpp"
#include "servoscope/generate/vcd_writer.hpp"
#include "servoscope/horn/horn_model.hpp"
#include "servoscope/serial/dynamixel.hpp"
#include "servoscope/world/geometry.hpp"

namespace servoscope {
namespace {

// The horn's angle at any instant, from the model's segments.
class HornNow final : public HornSink {
 public:
  void on_segment(const HornSegment& s) override { last_ = s, have_ = true; }
  bool have() const { return have_; }
  double at(Tick t) const {
    if (t >= last_.to || last_.to == last_.from) return last_.b;
    return last_.a + (last_.b - last_.a) * static_cast<double>(t - last_.from) / static_cast<double>(last_.to - last_.from);
  }

 private:
  HornSegment last_;
  bool have_ = false;
};

// The sensor front end the firmware expects: 10 mV per cm, into 5 V.
constexpr double kMillivoltsPerMetre = 1000;
constexpr double kAvcc = 5000;

enum Var : std::size_t { kPin, kPort, kX, kY, kHeading, kHorn, kSteering, kS1 };

// The bus: UDR0's writes as the bytes go out on the wire (one after the
// other, 10 bits each at the spec's baud), parsed as Protocol 1.0 packets;
// each Goal Position the spec's servo is sent becomes the horn's command.
class Bus final : public dxl::PacketSink {
 public:
  Bus(const DynamixelSpec& d, HornModel& horn, double cpu_hz)
      : d_(d), horn_(horn), byte_cycles_(static_cast<Tick>(std::llround(10 * cpu_hz / d.baud))),
        parser_(*this, dxl::ParserOptions{0, 0, 1}) {}
  void on_write(Tick t, std::uint8_t value) {
    UartByte b;
    b.start = std::max(t, free_);
    b.end = free_ = b.start + byte_cycles_;
    b.value = value;
    parser_.on_byte(b);
  }
  void on_packet(const dxl::Packet& p) override {
    goals_.clear();
    model_.apply(p, goals_);
    for (const dxl::GoalWrite& g : goals_)
      if (g.id == d_.id) horn_.command(p.end, d_.positions.degrees(g.position)), ++goals;
  }
  std::uint64_t goals = 0;

 private:
  const DynamixelSpec& d_;
  HornModel& horn_;
  Tick byte_cycles_, free_ = 0;
  dxl::PacketParser parser_;
  dxl::ServoModel model_;
  std::vector<dxl::GoalWrite> goals_;
};

struct Loop {
  const World& world;
  const ServoSpec& servo;
  Timescale ts;
  avr_t* avr = nullptr;
  HornNow now;
  HornModel horn;
  VcdWriter vcd;
  Pose pose;
  Tick step = 0, end = 0;
  double dt = 0;
  Tick rise = -1;
  std::vector<avr_irq_t*> adc;
  std::vector<double> written;  // the robot's variables as last written (a VCD holds changes)
  bool stop = false;
  std::string why;
  Tick stopped_at = 0;
  std::uint64_t pulses = 0;

  std::optional<Bus> bus;

  Loop(const World& w, const ServoSpec& s, Timescale t, std::FILE* out, const std::string& comment, bool on_bus)
      : world(w), servo(s), ts(t), horn(s, t, now), vcd(out, t, signals(on_bus), comment), written(kS1 + 6, NAN) {
    pose.at = w.robot.start;
    pose.heading_deg = w.robot.heading_deg;
  }

  static std::vector<VcdWriter::Signal> signals(bool on_bus) {
    std::vector<VcdWriter::Signal> v{on_bus ? VcdWriter::Signal{"UDR0", 8, false, "", true} : VcdWriter::Signal{"OC1A", 1, false, ""},
                                     {"PORTD", 8, false, ""}};
    for (const char* n : {"x_m", "y_m", "heading_deg", "horn_deg", "steering_deg"}) v.push_back({n, 64, true, "robot"});
    for (int i = 1; i <= 6; ++i) v.push_back({fmt::format("s{}_m", i), 64, true, "robot"});
    return v;
  }

  void real(Tick t, std::size_t var, double v) {
    // to the micrometre (the VCD's six decimals): an unchanged figure is not written again
    const double r = std::round(v * 1e6) / 1e6;
    if (r == written[var]) return;
    written[var] = r;
    vcd.change_real(t, var, r);
  }

  void on_pin(std::uint32_t value) {
    const Tick t = static_cast<Tick>(avr->cycle);
    vcd.change(t, kPin, Value{value & 1u, true});
    if (value & 1u) {
      rise = t;
    } else if (rise >= 0) {
      horn.on_pulse(Pulse{rise, t, -1, 0, 0});
      ++pulses;
      rise = -1;
    }
  }

  void on_udr(std::uint32_t value) {
    const Tick t = static_cast<Tick>(avr->cycle);
    vcd.change(t, kPin, Value{value & 0xffu, true});
    bus->on_write(t, static_cast<std::uint8_t>(value));
  }

  void on_port(std::uint32_t value) { vcd.change(static_cast<Tick>(avr->cycle), kPort, Value{value & 0xffu, true}); }

  // One physics step at `t`: the pose now, what the sensors see from it,
  // the steering the horn gives, and the pose one step on.
  void physics(Tick t) {
    horn.run_to(t);
    // before the first pulse the horn is where [servo].start_deg says, or straight ahead
    const double horn_deg = now.have() ? now.at(t) : servo.start_deg.value_or(world.robot.straight_deg);
    const double steering = steering_of_horn(world.robot, horn_deg);
    real(t, kX, pose.at.x);
    real(t, kY, pose.at.y);
    real(t, kHeading, pose.heading_deg);
    real(t, kHorn, horn_deg);
    real(t, kSteering, steering);
    for (std::size_t i = 0; i < 6; ++i) {
      const double d = sensor_range(pose.at, pose.heading_deg + world.sensors.angles_deg[i], world.sensors.beam_deg,
                                    world.sensors.range_m, world.walls);
      real(t, kS1 + i, d);
      const double mv = std::min(kAvcc, std::round(d * kMillivoltsPerMetre));
      avr_raise_irq(adc[i], static_cast<std::uint32_t>(mv));
    }
    const Nearest n = nearest_wall(pose.at, world.walls);
    if (n.distance <= world.robot.radius_m) {
      finish(t, fmt::format("the robot touched the wall of line {} at ({:.3f}, {:.3f}) m", world.walls[n.wall].line,
                            n.point.x, n.point.y));
      return;
    }
    if (pose.at.x >= world.goal.x_m) {
      finish(t, fmt::format("the robot passed the goal, x = {} m", world.goal.x_m));
      return;
    }
    if (t >= end) {
      finish(t, "the run's duration is over");
      return;
    }
    pose = bicycle_step(world.robot, pose, steering, dt);
  }

  void finish(Tick t, std::string reason) {
    stop = true;
    why = std::move(reason);
    stopped_at = t;
  }
};

void pin_changed(avr_irq_t*, std::uint32_t value, void* param) { static_cast<Loop*>(param)->on_pin(value); }
void port_written(avr_irq_t*, std::uint32_t value, void* param) { static_cast<Loop*>(param)->on_port(value); }
void udr_written(avr_irq_t*, std::uint32_t value, void* param) { static_cast<Loop*>(param)->on_udr(value); }
avr_cycle_count_t physics_step(avr_t*, avr_cycle_count_t when, void* param) {
  auto* loop = static_cast<Loop*>(param);
  loop->physics(static_cast<Tick>(when));
  return loop->stop ? 0 : when + static_cast<avr_cycle_count_t>(loop->step);
}
// A sleeping CPU is not paced to the wall clock (simavr's default sleeps):
// the loop runs as fast as the host can.
void no_sleep(avr_t*, avr_cycle_count_t) {}

int run(int argc, char** argv) {
  CLI::App app{
      "servoscope-corridor: runs corridor firmware under simavr in a simulated corridor, closing the loop: the "
      "world's distances go to the firmware's ADC, its servo pulses turn the horn (the spec's [servo] model), the "
      "horn steers the robot (kinematic bicycle model). Writes one VCD with the pin, the state and the robot's track. "
      "The robot's motion is predicted, not measured. Usually run through scripts/corridor."};
  std::string firmware, world_path, spec_path, out_path;
  std::string duration_text, step_text = "1ms";
  app.add_option("--firmware", firmware,
                 "the corridor firmware ELF (firmware/corridor.c or, with a [dynamixel] spec, firmware/corridor_dynamixel.c, "
                 "built with -DCORRIDOR_LIVE)")
      ->required();
  app.add_option("--world", world_path, "the world file (docs/corridor.md)")->required();
  app.add_option("--spec", spec_path, "the spec whose [servo] table turns pulses into the horn's angle")->required();
  app.add_option("-o,--output", out_path, "the VCD to write")->required();
  app.add_option("--duration", duration_text, "simulated time to run at most (default: the world's goal.timeout_s)");
  app.add_option("--step", step_text, "the physics step (default 1ms)");
  CLI11_PARSE(app, argc, argv);

  World world = load_world(world_path);
  const Spec spec = load_spec(spec_path);
  if (!spec.servo)
    throw InputError({spec_path, 0, 0}, "the loop needs the servo's [servo] table (the horn model) in the spec");
  const bool on_bus = spec.dynamixel.has_value();
  // straight ahead, unless the world says: the servo's mid angle
  if (!world.robot.straight_given)
    world.robot.straight_deg = on_bus ? spec.dynamixel->positions.max_deg / 2 : (spec.angle_min + spec.angle_max) / 2;

  elf_firmware_t fw{};
  if (elf_read_firmware(firmware.c_str(), &fw) != 0) throw InputError({firmware, 0, 0}, "simavr cannot read this ELF");
  if (fw.mmcu[0] == 0) throw InputError({firmware, 0, 0}, "the ELF names no MCU (its .mmcu section: AVR_MCU)");
  avr_t* avr = avr_make_mcu_by_name(fw.mmcu);
  if (!avr) throw InputError({firmware, 0, 0}, fmt::format("simavr knows no MCU '{}'", fw.mmcu));
  avr_init(avr);
  avr->log = 1;  // errors only
  avr_load_firmware(avr, &fw);
  if (avr->frequency == 0 || 1'000'000'000'000'000 % avr->frequency != 0)
    throw InputError({firmware, 0, 0}, fmt::format("a CPU clock of {} Hz is no whole number of femtoseconds a cycle", avr->frequency));
  avr->sleep = no_sleep;
  // simavr 1.6 polls INT0 and INT1 (PD2, PD3) every cycle while the pin is
  // low and the level mode is set, enabled or not (its "strict" level
  // triggering, on by default): the state on PORTD drives those pins, and
  // the sleeping CPU ran at busy-wait speed. The firmware enables neither
  // interrupt, so nothing it can see changes (docs/corridor.md).
  for (std::uint8_t i = 0; i < 2; ++i) avr_extint_set_strict_lvl_trig(avr, i, 0);
  avr->vcc = avr->avcc = avr->aref = static_cast<std::uint32_t>(kAvcc);
  // time is the CPU's cycle count: ticks of one cycle (62.5 ns at 16 MHz)
  const Timescale ts{static_cast<Femtos>(1'000'000'000'000'000 / avr->frequency)};

  auto duration_of = [](const std::string& option, const std::string& text) {
    auto d = parse_duration(text);
    if (!d) throw InputError({option, 0, 0}, fmt::format("'{}' is not a duration ({})", text, kTimeUnits));
    return *d;
  };
  const Femtos step = duration_of("--step", step_text);
  const Femtos duration = duration_text.empty() ? world.goal.timeout : duration_of("--duration", duration_text);
  if (step <= 0 || step > 100'000'000'000'000) throw InputError({"--step", 0, 0}, "the physics step must be above 0 and at most 100 ms");

  std::FILE* out = std::fopen(out_path.c_str(), "wb");
  if (!out) throw InputError({out_path, 0, 0}, "cannot write the VCD");
  const std::string comment = fmt::format(
      "servoscope-corridor: {} in world {} ({}), servo {} from {}. {} and PORTD are the simulated chip's; "
      "everything in scope robot is predicted by models (horn: docs/servo-model.md; motion: kinematic bicycle, "
      "docs/corridor.md), not measured",
      firmware, world.name, world_path, spec.servo->model.empty() ? "[servo]" : spec.servo->model, spec_path,
      on_bus ? "UDR0 (each write, a byte on the bus)" : "OC1A");
  Loop loop(world, *spec.servo, ts, out, comment, on_bus);
  loop.avr = avr;
  loop.step = ts.floor_ticks(step);
  loop.dt = seconds_from_femtos(loop.step * ts.fs_per_tick);
  loop.end = ts.floor_ticks(duration);
  for (int i = 0; i < 6; ++i) loop.adc.push_back(avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + i));
  loop.vcd.change(0, kPort, Value{0, true});
  if (on_bus) {
    loop.bus.emplace(*spec.dynamixel, loop.horn, static_cast<double>(avr->frequency));
    // simavr's USART usleeps on every poll of its status register (and
    // echoes lines to the console) by default: off, to run at full speed
    std::uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_POLL_SLEEP | AVR_UART_FLAG_STDIO);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), udr_written, &loop);
  } else {
    loop.vcd.change(0, kPin, Value{0, true});
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 1), pin_changed, &loop);
  }
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_REG_PORT), port_written, &loop);
  loop.physics(0);
  avr_cycle_timer_register(avr, static_cast<avr_cycle_count_t>(loop.step), physics_step, &loop);

  int state = cpu_Running;
  while (!loop.stop && state != cpu_Done && state != cpu_Crashed) state = avr_run(avr);
  if (!loop.stop) loop.finish(static_cast<Tick>(avr->cycle), state == cpu_Crashed ? "the firmware crashed" : "the firmware stopped");
  loop.vcd.finish(loop.stopped_at);
  const bool ok = std::fclose(out) == 0;
  if (!ok) throw InputError({out_path, 0, 0}, "cannot write the VCD");
  fmt::print(stderr, "servoscope-corridor: {} ({} {}, {:.3f} s simulated): {}\n", out_path,
             on_bus ? loop.bus->goals : loop.pulses, on_bus ? "goal positions" : "pulses", ts.seconds(loop.stopped_at),
             loop.why);
  return state == cpu_Crashed ? 3 : 0;
}

}  // namespace
}  // namespace servoscope

int main(int argc, char** argv) {
  try {
    return servoscope::run(argc, argv);
  } catch (const servoscope::InputError& e) {
    fmt::print(stderr, "{}: error: {}\n", servoscope::format_location(e.where()), e.message());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "servoscope-corridor: error: {}\n", e.what());
    return 2;
  }
}
