#include "client/cli/cli_errors.h"

#include <iostream>
#include <regex>
#include <vector>

namespace exomap::client {
namespace {

std::string& ServerAddress() {
  static std::string address = "127.0.0.1:50051";
  return address;
}

// The subcommands the parser entered, outermost first: {exomap, sessions, show}.
std::vector<CLI::App*> EnteredPath(CLI::App& app) {
  std::vector<CLI::App*> path = {&app};
  for (auto entered = app.get_subcommands(); !entered.empty();
       entered = path.back()->get_subcommands()) {
    path.push_back(entered.front());
  }
  return path;
}

// "exomap sessions show": the program and the subcommands the parser had entered, down to
// `last` when given.
std::string CommandPath(CLI::App& app, const CLI::App* last = nullptr) {
  std::string path = "exomap";
  for (const CLI::App* at : EnteredPath(app)) {
    if (at != &app) path += " " + at->get_name();
    if (at == last) break;
  }
  return path;
}

// "list, show, delete, watch": the subcommands `app` offers.
std::string SubcommandNames(CLI::App& app) {
  std::string names;
  for (const CLI::App* sub :
       app.get_subcommands([](CLI::App* s) { return !s->get_name().empty(); })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return names;
}

// "--json" of "--json=1".
std::string FlagName(const std::string& word) { return word.substr(0, word.find('=')); }

// For "A subcommand is required": the subcommands there are, and the word typed instead of
// one if any ("exomap versions show").
std::string UnknownCommand(CLI::App& app) {
  CLI::App& at = *EnteredPath(app).back();
  const std::vector<std::string> left = at.remaining();
  const std::string where = CommandPath(app);
  if (left.empty()) return "`" + where + "` needs a command: " + SubcommandNames(at);
  const std::string& word = left.front();
  if (word.rfind('-', 0) == 0) {
    return "`" + where + "` has no option " + FlagName(word) +
           " and needs a command: " + SubcommandNames(at);
  }
  return "'" + word + "' is no command of `" + where +
         "`; the commands are: " + SubcommandNames(at);
}

// For a flag of the last subcommand typed before it ("exomap --json sessions list"): where it
// goes. Empty when no such flag was left over.
std::string MisplacedFlag(CLI::App& app) {
  const std::vector<CLI::App*> path = EnteredPath(app);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    for (const std::string& word : path[i]->remaining()) {
      const std::string flag = FlagName(word);
      if (flag.rfind('-', 0) == 0 && path.back()->get_option_no_throw(flag) != nullptr) {
        return flag + " belongs after the subcommand: `" + CommandPath(app) + " ... " + flag + "`";
      }
    }
  }
  return "";
}

// For CLI11's "The following arguments were not expected: x --clearance" (its words in reverse
// order): the first word the command did not take, in command-line order. Empty when none.
std::string UnexpectedWord(CLI::App& app) {
  for (CLI::App* at : EnteredPath(app)) {
    const std::vector<std::string> left = at->remaining();
    if (left.empty()) continue;
    const std::string& word = left.front();
    const std::string where = CommandPath(app, at);
    if (word.rfind('-', 0) == 0) return "`" + where + "` has no option " + FlagName(word);
    return "`" + where + "` takes no argument '" + word + "'";
  }
  return "";
}

// What an option takes, after its type name ("INT" -> "a whole number").
std::string WhatItTakes(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  if (type == "UINT") return "a whole number ≥ 0";
  if (type == "INT") return "a whole number";
  if (type == "FLOAT") return "a number";
  return type.empty() ? "another value" : type;
}

// For CLI11's "Could not convert: --vertex = x": what the option takes. Empty when the
// message is not that or names no option of the command.
std::string NotANumber(CLI::App& app, const std::string& message) {
  const std::string prefix = "Could not convert: ";
  const size_t equals = message.find(" = ");
  if (message.rfind(prefix, 0) != 0 || equals == std::string::npos) return "";
  const std::string name = message.substr(prefix.size(), equals - prefix.size());
  const std::string value = message.substr(equals + 3);
  for (CLI::App* at : EnteredPath(app)) {
    if (const CLI::Option* option = at->get_option_no_throw(name)) {
      return name + ": takes " + WhatItTakes(*option) + ", got '" + value + "'";
    }
  }
  return "";
}

// For CLI11's "--server: 1 required TEXT missing" (a flag last on the line without its value).
std::string MissingValue(const std::string& message) {
  static const std::regex missing(R"(^(\S+): \d+ required \S+ missing$)");
  std::smatch m;
  if (!std::regex_match(message, m, missing)) return "";
  return m[1].str() + " needs a value after it";
}

// CLI11 messages on one line.
std::string OneLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) {
    text.replace(at, 1, "; ");
  }
  return text;
}

// A clearer line than CLI11's for the mistakes made most, or CLI11's own.
std::string Explain(CLI::App& app, const CLI::ParseError& e) {
  const std::string message = e.what();
  std::string better;
  if (message.rfind("A subcommand is required", 0) == 0) better = UnknownCommand(app);
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    better = MisplacedFlag(app);
    if (better.empty()) better = UnexpectedWord(app);
  }
  if (better.empty() && dynamic_cast<const CLI::ConversionError*>(&e)) {
    better = NotANumber(app, message);
  }
  if (better.empty()) better = MissingValue(message);
  return better.empty() ? OneLine(message) : better;
}

// `text` as one line a terminal shows as written: control bytes (newlines, ANSI escapes, DEL)
// as \xHH, other bytes kept (UTF-8 stays readable), and at most about 1 KiB: a longer line
// keeps its start and its end around "...(N bytes omitted)...". Command lines and files
// hold what anyone typed or named, e.g. a 100 KB word or a path with an escape sequence.
std::string SafeLine(const std::string& text) {
  constexpr size_t kKeep = 480;  // bytes kept at each end of a long line
  auto escaped = [](const std::string& part) {
    std::string out;
    for (unsigned char c : part) {
      if (c >= 0x20 && c != 0x7f) {
        out.push_back(static_cast<char>(c));
      } else {
        static const char* kHex = "0123456789abcdef";
        out += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
      }
    }
    return out;
  };
  if (text.size() <= 2 * kKeep + 64) return escaped(text);
  auto is_continuation = [&](size_t at) { return (text[at] & 0xc0) == 0x80; };
  size_t head = kKeep, tail = text.size() - kKeep;
  while (head > 0 && is_continuation(head)) --head;  // cut between characters
  while (tail < text.size() && is_continuation(tail)) ++tail;
  return escaped(text.substr(0, head)) + "...(" + std::to_string(tail - head) +
         " bytes omitted)..." + escaped(text.substr(tail));
}

}  // namespace

void SetServerAddressForErrors(const std::string& address) { ServerAddress() = address; }

std::string ErrorLine(const core::Status& status) {
  const bool from_daemon = status.message().rfind("exomapd is shutting down", 0) == 0;
  if (status.code() != core::StatusCode::kUnavailable || from_daemon) return status.ToString();
  return std::string(core::StatusCodeName(status.code())) + ": cannot reach exomapd at " +
         ServerAddress() +
         " (is it running? start it with `exomapd --store FILE`, or pass --server HOST:PORT)";
}

int Fail(const core::Status& status) {
  std::cerr << "exomap: " << SafeLine(ErrorLine(status)) << "\n";
  return 1;
}

int UsageError(const std::string& message) {
  std::cerr << "exomap: " << SafeLine(message) << "\n";
  return 2;
}

int ExitOnParseError(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
  return UsageError(Explain(app, e) + " (see `" + CommandPath(app) + " --help`)");
}

}  // namespace exomap::client
