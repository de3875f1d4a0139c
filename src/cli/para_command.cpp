#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "servoscope/plot/plot.hpp"
#include "output_file.hpp"
#include "servoscope/base/diagnostic.hpp"
#include "servoscope/para/para.hpp"
#include "servoscope/read/sensor_log.hpp"
#include "servoscope/check/spec.hpp"

namespace servoscope::cli {
namespace {

using nlohmann::json;

struct ParaOptions {
  std::vector<std::string> evidence;  // MU LAMBDA
  std::string grid, sensors, spec, control, chain, json, lattice;
};

[[noreturn]] void usage(const std::string& msg) { throw CLI::ValidationError("para", msg); }

int permille_arg(const std::string& text, const char* what, int lo, int hi) {
  auto v = para::parse_permille(text);
  if (!v || *v < lo || *v > hi)
    usage(fmt::format("{} '{}' must be a decimal from {} to {} with at most 3 decimals", what, text,
                      para::format_permille(lo), para::format_permille(hi)));
  return *v;
}

json state_json(int state, const Spec* spec) {
  json j{{"state", state}, {"name", para::state_name(state)}, {"symbol", para::state_symbol(state)}};
  if (const StateSpec* s = spec ? spec->state(state) : nullptr) {
    j["action"] = s->action;
    j["angle_deg"] = s->angle_deg ? json(*s->angle_deg) : json(nullptr);
    j["width_s"] = seconds_from_femtos(s->width);
  }
  return j;
}

std::string action_text(int state, const Spec* spec) {
  const StateSpec* s = spec ? spec->state(state) : nullptr;
  if (!s) return "";
  std::string angle = s->angle_deg ? fmt::format("{:g}°, ", *s->angle_deg) : "";
  return fmt::format("{} → {}{:g} ms", s->action, angle, seconds_from_femtos(s->width) * 1e3);
}

int run(const ParaOptions& o) {
  const int modes = (!o.evidence.empty()) + (!o.grid.empty()) + (!o.sensors.empty() && o.lattice.empty()) + (!o.lattice.empty());
  if (modes != 1) usage("give MU LAMBDA, or --grid STEP, or --sensors LOG.csv, or --lattice OUT (one of them)");
  if (!o.evidence.empty() && o.evidence.size() != 2) usage("give two values: MU LAMBDA");

  std::optional<Spec> spec;
  if (!o.spec.empty()) spec = load_spec(o.spec);
  if (!o.sensors.empty() && !spec) usage("--sensors needs --spec for the evidence mapping and the states");
  pa_control c = spec ? spec->control : pa_control PA_CONTROL_DEFAULT;
  para::Chain chain = spec ? spec->chain : para::Chain::canonical;
  if (!o.control.empty()) {
    std::vector<int> v;
    std::string_view rest = o.control;
    while (true) {
      auto comma = rest.find(',');
      v.push_back(permille_arg(std::string(rest.substr(0, comma)), "control value", -1000, 1000));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (v.size() != 4) usage("--control takes four values: C1,C2,C3,C4 (upper and lower certainty, upper and lower contradiction)");
    c = {static_cast<int16_t>(v[0]), static_cast<int16_t>(v[1]), static_cast<int16_t>(v[2]), static_cast<int16_t>(v[3])};
    if (c.c2 >= c.c1 || c.c4 >= c.c3) usage("--control needs C2 < C1 and C4 < C3");
  }
  if (o.chain == "seed") chain = para::Chain::seed;
  else if (o.chain == "canonical") chain = para::Chain::canonical;
  const Spec* sp = spec ? &*spec : nullptr;
  const char* chain_name = chain == para::Chain::seed ? "seed" : "canonical";
  const std::string control_text = fmt::format("{},{},{},{}", para::format_permille(c.c1), para::format_permille(c.c2),
                                               para::format_permille(c.c3), para::format_permille(c.c4));
  if (!o.lattice.empty()) {
    PlotContext pc;
    pc.spec = sp;
    pc.control = c;
    pc.chain = chain;
    if (!o.sensors.empty()) {
      pc.trajectory = load_trajectory(o.sensors, spec->evidence);
      pc.trajectory_source = o.sensors;
    }
    render_plot(PlotKind::lattice, pc, o.lattice);
    fmt::print("wrote {}\n", o.lattice);
    return 0;
  }
  OutputFile out;
  if (!o.json.empty()) out = OutputFile(o.json);

  if (!o.evidence.empty()) {
    const int mu = permille_arg(o.evidence[0], "MU", 0, 1000), la = permille_arg(o.evidence[1], "LAMBDA", 0, 1000);
    para::Evaluation e = para::evaluate(mu, la, c, chain);
    if (out.is_open()) {
      json j = state_json(e.state, sp);
      j["mu"] = mu / 1000.0;
      j["lambda"] = la / 1000.0;
      j["gc"] = e.gc / 1000.0;
      j["gct"] = e.gct / 1000.0;
      j["real_certainty"] = e.real_certainty;
      j["resultant_evidence"] = e.resultant_evidence;
      j["interval"] = e.interval;
      j["chain"] = chain_name;
      out.write(j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
      out.commit();
    }
    if (!out.is_stdout()) {
      fmt::print("μ {}  λ {}   Gc {}  Gct {}   state {} {} ({})\n", para::format_permille(mu), para::format_permille(la),
                 para::format_permille(e.gc), para::format_permille(e.gct), e.state, para::state_symbol(e.state),
                 para::state_name(e.state));
      fmt::print("  real certainty {:.4f}  resultant evidence μER {:.4f}  interval φ {:.4f}\n", e.real_certainty,
                 e.resultant_evidence, e.interval);
      fmt::print("  chain {}, control {}\n", chain_name, control_text);
      if (auto a = action_text(e.state, sp); !a.empty()) fmt::print("  action: {}\n", a);
    }
    return 0;
  }

  if (!o.grid.empty()) {
    const int step = permille_arg(o.grid, "STEP", 1, 1000);
    if (1000 % step != 0) usage(fmt::format("STEP {} must divide 1 (0.01, 0.05, 0.1, …)", o.grid));
    para::GridCounts g = para::grid(step, c, chain);
    if (out.is_open()) {
      json states = json::object();
      for (int s = 1; s <= para::kStates; ++s) states[std::to_string(s)] = g.states[static_cast<std::size_t>(s)];
      out.write(json{{"step", step / 1000.0}, {"chain", chain_name}, {"points", g.points}, {"states", states},
                     {"none", g.states[0]}}.dump(2) + "\n");
      out.commit();
    }
    if (!out.is_stdout()) {
      fmt::print("grid step {}: {} points of the unit square, chain {}, control {}\n", para::format_permille(step),
                 g.points, chain_name, control_text);
      fmt::print("  {:>5}  {:<6} {:>8} {:>7}  {}\n", "state", "", "points", "share", "name");
      for (int s = 1; s <= para::kStates; ++s) {
        auto n = g.states[static_cast<std::size_t>(s)];
        fmt::print("  {:>5}  {:<6} {:>8} {:>6.2f}%  {}\n", s, para::state_symbol(s), n, 100.0 * static_cast<double>(n) / static_cast<double>(g.points),
                   para::state_name(s));
      }
      fmt::print("  {:>5}  {:<6} {:>8} {:>6.2f}%  {}\n", "none", "", g.states[0],
                 100.0 * static_cast<double>(g.states[0]) / static_cast<double>(g.points), "no state: the chain decides nothing");
    }
    return 0;
  }

  // --sensors: evidence and state for each row of the log, as it is read
  SensorLog log(o.sensors, sp->evidence);
  EvidenceRow row;
  bool first = true;
  if (out.is_open()) out.write("[");
  else
    fmt::print("{:>12}  {:>6} {:>6} {:>6} {:>6}  {:>5} {:<6} {}\n", "time_s", "μ", "λ", "Gc", "Gct", "state", "", "action");
  while (log.next(row)) {
    const para::Evaluation e = para::evaluate(row.mu, row.lambda, c, chain);
    const double t = static_cast<double>(row.time) / 1e12;
    if (out.is_open()) {
      json j = state_json(e.state, sp);
      j["time_s"] = t;
      j["mu"] = e.mu / 1000.0;
      j["lambda"] = e.lambda / 1000.0;
      j["gc"] = e.gc / 1000.0;
      j["gct"] = e.gct / 1000.0;
      j["line"] = row.line;
      out.write((first ? "\n  " : ",\n  ") + j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    } else {
      const StateSpec* st = sp->state(e.state);
      fmt::print("{:>12.6f}  {:>6} {:>6} {:>6} {:>6}  {:>5} {:<6} {}\n", t, para::format_permille(e.mu),
                 para::format_permille(e.lambda), para::format_permille(e.gc), para::format_permille(e.gct), e.state,
                 para::state_symbol(e.state), st ? st->action : "");
    }
    first = false;
  }
  if (out.is_open()) {
    out.write("\n]\n");
    out.commit();
  }
  return 0;
}

}  // namespace

Run setup_para(CLI::App& app) {
  auto o = std::make_shared<ParaOptions>();
  app.add_option("MU LAMBDA", o->evidence, "Favourable and unfavourable evidence, 0..1 (exact to 0.001).")->expected(0, 2);
  app.add_option("--grid", o->grid, "Evaluate every point of the unit square at this step (e.g. 0.01) and count the states.");
  app.add_option("--sensors", o->sensors, "A log of the six ultrasonic distances (time_s then one column per sensor).");
  app.add_option("--spec", o->spec, "Spec with [para] control values, [evidence] mapping and [[state]] actions.");
  app.add_option("--control", o->control, "Control values C1,C2,C3,C4: upper/lower certainty, upper/lower contradiction "
                                          "(default 0.5,-0.5,0.5,-0.5, or the spec's).");
  app.add_option("--chain", o->chain, "canonical (default): the reference chain; seed: the paper's code as printed, errata included.")
      ->check(CLI::IsMember({"canonical", "seed"}));
  app.add_option("--json", o->json, "Write JSON to this file (- for standard output).");
  app.add_option("--lattice", o->lattice,
                 "Draw the lattice: the 12 regions of the (μ, λ) square for the control values, and --sensors' trajectory "
                 "(.svg, .png or .pdf; gnuplot).");
  app.footer(
      "Examples:\n"
      "  servoscope para 0.7 0.4 --spec specs/corridor-robot.toml   state 5, and the servo angle it commands\n"
      "  servoscope para --grid 0.01 --chain seed                     the seed's 1777 undecided points\n"
      "  servoscope para --sensors log.csv --spec specs/corridor-robot.toml\n"
      "  servoscope para --lattice lattice.svg --spec specs/corridor-robot.toml --sensors log.csv\n"
      "Evidence is exact per-mille arithmetic, the same as the firmware's (include/servoscope/para/para_analyzer.h).");
  return [o] { return run(*o); };
}

}  // namespace servoscope::cli
