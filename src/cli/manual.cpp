// servoscope(1) and the bash completion, written from the command line's own
// definition (the CLI11 apps of every subcommand): each option, its value and
// its help are those --help shows, so neither can drift from the tool. The
// build writes both (src/cli/CMakeLists.txt); `servoscope manual` prints them.
#include "manual.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <sstream>

namespace servoscope::cli {
namespace {

// Text for roff: backslashes escaped, a leading '.' or '\'' made literal,
// the help's line breaks joined into one paragraph.
std::string roff(std::string_view text, bool join_lines = true) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (c == '\n' && join_lines) c = ' ';
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') out += "\\e";
    else if (c == '-') out += "\\-";
    else out += c;
    line_start = c == '\n';
  }
  return out;
}

// An option's names as --help prints them: "-s, --signal".
std::string names(const CLI::Option* o) {
  std::string s;
  for (const auto& n : o->get_snames()) s += (s.empty() ? "-" : ", -") + n;
  for (const auto& n : o->get_lnames()) s += (s.empty() ? "--" : ", --") + n;
  return s;
}

// As --help decides it: an option with a value has a type name (TEXT, UINT…)
// or an option text; a flag has neither.
bool takes_value(const CLI::Option* o) {
  return o->get_type_size() != 0 && (!o->get_type_name().empty() || !o->get_option_text().empty());
}

// -h/--help is every command's, and said once in the page.
bool is_help(const CLI::Option* o) {
  const auto& l = o->get_lnames();
  return std::find(l.begin(), l.end(), "help") != l.end() || std::find(l.begin(), l.end(), "help-all") != l.end();
}

// The options of a subcommand and of its option groups, in --help's order,
// with the title of the group each belongs to ("" for the ungrouped).
struct Grouped {
  std::string group, description;
  std::vector<const CLI::Option*> options;
};

std::vector<Grouped> options_of(const CLI::App& app) {
  std::vector<Grouped> out;
  Grouped own{"", "", {}};
  for (const CLI::Option* o : app.get_options())
    if (o->nonpositional() && !is_help(o)) own.options.push_back(o);
  out.push_back(own);
  for (const CLI::App* g : app.get_subcommands([](const CLI::App* s) { return s->get_name().empty(); })) {
    Grouped gr{g->get_group(), g->get_description(), {}};
    for (const CLI::Option* o : g->get_options())
      if (o->nonpositional() && !is_help(o)) gr.options.push_back(o);
    if (!gr.options.empty()) out.push_back(gr);
  }
  return out;
}

std::vector<const CLI::Option*> positionals_of(const CLI::App& app) {
  std::vector<const CLI::Option*> out;
  for (const CLI::Option* o : app.get_options())
    if (!o->nonpositional()) out.push_back(o);
  return out;
}

std::vector<const CLI::App*> commands_of(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty() && !s->get_group().empty(); });
}

// A value's placeholder: the option text CLI11 shows, else its type's name.
std::string value_name(const CLI::Option* o) {
  std::string t = o->get_option_text().empty() ? o->get_type_name() : o->get_option_text();
  return t.empty() ? "VALUE" : t;
}

}  // namespace

std::string man_page(const CLI::App& app, std::string_view version) {
  std::ostringstream m;
  m << ".\\\" servoscope(1), written by `servoscope manual --man` from the command line's definition.\n";
  m << ".TH SERVOSCOPE 1 \"\" \"" << roff(version) << "\" \"User Commands\"\n";
  m << ".SH NAME\nservoscope \\- measure servo pulses in captures and check them against the servo's timing spec\n";
  m << ".SH SYNOPSIS\n.B servoscope\n.I command\n.RI [ options ]\n.I file\n\\&...\n.br\n"
       ".B servoscope\n.RB [ \\-\\-help | \\-\\-version ]\n";
  m << ".SH DESCRIPTION\n";
  // the program's description: its first paragraph as text, its examples as they are
  const std::string d = app.get_description();
  const auto cut = d.find("\n\n");
  m << roff(d.substr(0, cut)) << "\n";
  if (cut != std::string::npos) m << ".PP\n.nf\n" << roff(d.substr(cut + 2), false) << "\n.fi\n";
  m << ".SH COMMANDS\nEvery command takes\n.B \\-h, \\-\\-help\nto print its options.\n";
  for (const CLI::App* sub : commands_of(app)) {
    std::string usage = "servoscope " + sub->get_name();
    for (const CLI::Option* p : positionals_of(*sub)) usage += " " + p->get_name(true) + (p->get_items_expected_max() > 1 ? "..." : "");
    m << ".SS \"" << roff(usage) << " [options]\"\n" << roff(sub->get_description()) << "\n";
    for (const CLI::Option* p : positionals_of(*sub))
      m << ".TP\n.I " << roff(p->get_name(true)) << "\n" << roff(p->get_description()) << "\n";
    for (const Grouped& g : options_of(*sub)) {
      if (!g.group.empty()) m << ".PP\n.I " << roff(g.description.empty() ? g.group : g.description) << "\n";
      for (const CLI::Option* o : g.options) {
        m << ".TP\n.B " << roff(names(o));
        if (takes_value(o)) m << " \" \" \\fI" << roff(value_name(o)) << "\\fR";
        m << "\n" << roff(o->get_description());
        if (!o->get_default_str().empty()) m << " (default: " << roff(o->get_default_str()) << ")";
        m << "\n";
      }
    }
    if (!sub->get_footer().empty()) m << ".PP\n.nf\n" << roff(sub->get_footer(), false) << "\n.fi\n";
  }
  m << ".SH EXIT STATUS\n"
       ".TP\n.B 0\nEvery check passed, on sound evidence.\n"
       ".TP\n.B 1\nA violation was found, or the evidence cannot carry a verdict (UNCERTAIN).\n"
       ".TP\n.B 2\nBad input or usage: a capture, spec or option that cannot be read, reported as "
       "\\fIfile\\fR:\\fIline\\fR:\\fIcol\\fR: error: ... (the reports are still written, with the error).\n";
  m << ".SH FILES\n.TP\n.I /usr/share/servoscope/specs/\n"
       "Example spec files: the generic 180\\(de hobby servo and the seed paper's corridor robot; "
       "their format is in README.md there.\n";
  m << ".SH EXAMPLES\n.nf\n"
       "servoscope check capture.vcd \\-\\-spec /usr/share/servoscope/specs/hobby\\-servo\\-180.toml \\-\\-junit servo.xml\n"
       "servoscope scan robot.sr\n"
       "sigrok\\-cli \\-d fx2lafw \\-c samplerate=1m \\-\\-time 2s \\-O csv | servoscope check \\- \\-\\-spec servo.toml\n"
       ".fi\n";
  m << ".SH SEE ALSO\n.BR gnuplot (1),\n.BR simavr (1),\n.BR sigrok\\-cli (1)\n";
  return m.str();
}

std::string bash_completion(const CLI::App& app) {
  std::ostringstream b;
  b << "# bash completion for servoscope, written by `servoscope manual --bash-completion`\n"
       "# from the command line's definition.\n"
       "_servoscope() {\n"
       "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} cmd= w\n"
       "  for w in \"${COMP_WORDS[@]:1:COMP_CWORD-1}\"; do\n"
       "    case $w in -*) ;; *) cmd=$w; break ;; esac\n"
       "  done\n"
       "  local opts= values= choices=\n"
       "  case $cmd in\n";
  std::string commands;
  for (const CLI::App* sub : commands_of(app)) {
    commands += (commands.empty() ? "" : " ") + sub->get_name();
    std::string opts, values, choices;
    for (const Grouped& g : options_of(*sub))
      for (const CLI::Option* o : g.options) {
        std::vector<std::string> all;
        for (const auto& n : o->get_snames()) all.push_back("-" + n);
        for (const auto& n : o->get_lnames()) all.push_back("--" + n);
        for (const auto& n : all) {
          opts += (opts.empty() ? "" : " ") + n;
          if (takes_value(o)) values += (values.empty() ? "" : "|") + n;
        }
        // a value from a fixed set, as CLI11 names it: {a,b,c}
        const std::string t = o->get_type_name();
        const auto open = t.find('{'), close = t.rfind('}');
        if (takes_value(o) && open != std::string::npos && close != std::string::npos && close > open) {
          std::string set = t.substr(open + 1, close - open - 1);
          std::replace(set.begin(), set.end(), ',', ' ');
          for (const auto& n : all) choices += fmt::format("      {}) COMPREPLY=($(compgen -W '{}' -- \"$cur\")); return ;;\n", n, set);
        }
      }
    b << "    " << sub->get_name() << ")\n      opts='" << opts << "'\n";
    if (!choices.empty()) b << "      case $prev in\n" << choices << "      esac\n";
    b << "      values='" << values << "' ;;\n";
  }
  b << "    '') COMPREPLY=($(compgen -W '" << commands << " --help --version' -- \"$cur\")); return ;;\n"
       "  esac\n"
       "  # after an option that takes a value, or for the capture files: a path\n"
       "  if [[ $cur == -* ]] && ! [[ \"|$values|\" == *\"|$prev|\"* ]]; then\n"
       "    COMPREPLY=($(compgen -W \"$opts --help\" -- \"$cur\"))\n"
       "  else\n"
       "    compopt -o filenames 2>/dev/null\n"
       "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
       "  fi\n"
       "}\n"
       "complete -F _servoscope servoscope\n";
  return b.str();
}

}  // namespace servoscope::cli
