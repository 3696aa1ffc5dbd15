#include "sim/sim_usage.h"

#include <iostream>
#include <vector>

namespace exomap::sim {
namespace {

// The subcommands the parser entered, outermost first: {exomap-sim, scenario}.
std::vector<CLI::App*> EnteredPath(CLI::App& app) {
  std::vector<CLI::App*> path = {&app};
  for (auto entered = app.get_subcommands(); !entered.empty();
       entered = path.back()->get_subcommands()) {
    path.push_back(entered.front());
  }
  return path;
}

// "exomap-sim scenario": the program and the subcommands the parser entered.
std::string CommandPath(CLI::App& app) {
  std::string path = "exomap-sim";
  for (const CLI::App* at : EnteredPath(app)) {
    if (at != &app) path += " " + at->get_name();
  }
  return path;
}

// "scenario, walk, render-map": the subcommands `app` offers.
std::string SubcommandNames(CLI::App& app) {
  std::string names;
  for (const CLI::App* sub :
       app.get_subcommands([](CLI::App* s) { return !s->get_name().empty(); })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return names;
}

// For "A subcommand is required" and for words the command did not take: what was typed
// wrong, naming the commands or the option. Empty when nothing was left over.
std::string LeftOverWord(CLI::App& app) {
  for (CLI::App* at : EnteredPath(app)) {
    const std::vector<std::string> left = at->remaining();
    if (left.empty()) continue;
    const std::string word = left.front().substr(0, left.front().find('='));
    if (at == &app && word.rfind('-', 0) != 0) {
      return "'" + word + "' is no command of `exomap-sim`; the commands are: " +
             SubcommandNames(app);
    }
    if (word.rfind('-', 0) == 0) return "`" + CommandPath(app) + "` has no option " + word;
    return "`" + CommandPath(app) + "` takes no argument '" + word + "'";
  }
  return "";
}

// CLI11's message on one line.
std::string OneLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) {
    text.replace(at, 1, "; ");
  }
  return text;
}

// A clearer line than CLI11's for a missing or mistyped command or option, else CLI11's own.
std::string Explain(CLI::App& app, const CLI::ParseError& e) {
  const std::string message = e.what();
  std::string better = LeftOverWord(app);
  if (better.empty() && message.rfind("A subcommand is required", 0) == 0) {
    better = "`exomap-sim` needs a command: " + SubcommandNames(app);
  }
  return better.empty() ? OneLine(message) : better;
}

}  // namespace

int UsageError(const std::string& message) {
  std::cerr << "exomap-sim: " << OneLine(message) << "\n";
  return 2;
}

int ExitOnParseError(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
  return UsageError(Explain(app, e) + " (see `" + CommandPath(app) + " --help`)");
}

}  // namespace exomap::sim
