// Internal to the check stage's file readers (spec.cpp, world_file.cpp):
// typed, located access to a parsed TOML table, where an unknown key, a
// missing one or a value of the wrong kind is a file:line:col error.
#pragma once
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

class TomlReader {
 public:
  explicit TomlReader(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const toml::node* n, const std::string& msg) const {
    std::uint32_t line = n ? static_cast<std::uint32_t>(n->source().begin.line) : 0;
    std::uint32_t col = n ? static_cast<std::uint32_t>(n->source().begin.column) : 0;
    throw InputError({path_, line, col}, msg);
  }

  // Rejects keys the schema does not know, so a typo is never ignored.
  void only(const toml::table& t, std::string_view where, std::initializer_list<std::string_view> keys) const {
    for (auto&& [k, v] : t) {
      bool ok = false;
      for (auto key : keys) ok = ok || k.str() == key;
      if (!ok) {
        std::string list;
        for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
        fail(&v, fmt::format("unknown key '{}'{}; expected one of: {}", k.str(),
                             where.empty() ? std::string() : fmt::format(" in [{}]", where), list));
      }
    }
  }

  const toml::table* section(const toml::table& root, std::string_view name, bool required) const {
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) fail(nullptr, fmt::format("missing section [{}]", name));
      return nullptr;
    }
    if (!n->is_table()) fail(n, fmt::format("'{}' must be a table: [{}]", name, name));
    return n->as_table();
  }

  std::optional<double> number(const toml::table& t, std::string_view section, std::string_view key,
                               bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, fmt::format("[{}] needs '{}'", section, key));
      return std::nullopt;
    }
    double v = 0;
    if (auto i = n->as_integer()) v = static_cast<double>(i->get());
    else if (auto f = n->as_floating_point()) v = f->get();
    else fail(n, fmt::format("{}.{} must be a number", section, key));
    if (!std::isfinite(v)) fail(n, fmt::format("{}.{} must be finite", section, key));
    last_ = n;
    return v;
  }

  // A duration key: value × unit seconds, positive and below 9000 s.
  std::optional<Femtos> duration(const toml::table& t, std::string_view section, std::string_view key, double unit,
                                 bool required, bool allow_zero = false) const {
    auto v = number(t, section, key, required);
    if (!v) return std::nullopt;
    if (*v < 0 || (*v == 0 && !allow_zero) || *v * unit > 9000)
      fail(last_, fmt::format("{}.{} = {} is out of range (must be {} and below 9000 s)", section, key, *v,
                              allow_zero ? "≥ 0" : "> 0"));
    return femtos_from_seconds(*v * unit);
  }

  const toml::node* last() const { return last_; }

 private:
  std::string path_;
  mutable const toml::node* last_ = nullptr;
};

}  // namespace servoscope
