#include "servoscope/check/bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "toml_guard.hpp"

namespace servoscope {
namespace {

Location at(const std::string& path, const toml::node& n) {
  return {path, static_cast<std::uint32_t>(n.source().begin.line), static_cast<std::uint32_t>(n.source().begin.column)};
}

}  // namespace

std::vector<BenchSignal> load_bench(const std::string& path) { return parse_bench(read_toml_file(path, "bench"), path); }

std::vector<BenchSignal> parse_bench(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml(text, path, "bench");
  for (auto&& [k, v] : root)
    if (k.str() != "signals" && k.str() != "description")
      throw InputError(at(path, v), fmt::format("unknown key '{}' in a bench file; expected: signals, description", k.str()));
  if (const toml::node* d = root.get("description"); d && !d->is_string())
    throw InputError(at(path, *d), "description must be a string");
  const toml::node* n = root.get("signals");
  if (!n) throw InputError({path, 0, 0}, "a bench file needs a [signals] table: \"SIGNAL\" = \"spec.toml\", a line per servo");
  if (!n->is_table()) throw InputError(at(path, *n), "'signals' must be a table: [signals]");
  // relative spec paths are the bench file's, wherever servoscope runs
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::vector<BenchSignal> out;
  for (auto&& [k, v] : *n->as_table()) {
    const std::string name(k.str());
    if (!v.is_string())
      throw InputError(at(path, v), fmt::format("signals.\"{}\" must be a spec file's path: \"{}\" = \"specs/servo.toml\"", name, name));
    const std::string spec = v.as_string()->get();
    if (spec.empty()) throw InputError(at(path, v), fmt::format("signals.\"{}\" names no spec", name));
    if (name.empty()) throw InputError(at(path, v), "a signal's name is empty");
    const std::filesystem::path p(spec);
    out.push_back({name, (p.is_absolute() || folder.empty() ? p : folder / p).lexically_normal().string(), at(path, v)});
  }
  if (out.empty()) throw InputError(at(path, *n), "[signals] lists no signal: \"SIGNAL\" = \"spec.toml\", a line per servo");
  // toml++ keeps a table's keys sorted; the user's order is the file's
  std::stable_sort(out.begin(), out.end(), [](const BenchSignal& a, const BenchSignal& b) {
    return a.where.line != b.where.line ? a.where.line < b.where.line : a.where.col < b.where.col;
  });
  return out;
}

}  // namespace servoscope
