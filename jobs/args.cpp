#include "args.hpp"

#include <sstream>

#include "nav/core/csv_line.hpp"

namespace nav::cli {

Args::Args(const std::string& command, std::vector<FlagSpec> specs,
           const std::vector<std::string>& argv, std::size_t max_positional)
    : command_(command), specs_(std::move(specs)) {
  std::optional<std::size_t> stray;  // index in argv of the first argument too many
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
    } else if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      if (positional_.size() > max_positional && !stray) stray = i;
    } else {
      i = takeFlag(argv, i);
    }
  }
  if (stray && !help_) refuseStray(argv, *stray, max_positional);
}

std::size_t Args::takeFlag(const std::vector<std::string>& argv, std::size_t i) {
  std::string name = argv[i].substr(2);
  std::optional<std::string> inline_value;
  if (const auto eq = name.find('='); eq != std::string::npos) {
    inline_value = name.substr(eq + 1);
    name.resize(eq);
  }
  const FlagSpec* spec = find(name);
  if (!spec) throw usage("unknown option --" + name);
  std::string v;
  if (spec->value_name.empty()) {
    if (inline_value) throw usage("option --" + name + " takes no value");
    v = "1";
  } else if (inline_value) {
    v = *inline_value;
  } else {
    if (i + 1 >= argv.size())
      throw usage("option --" + name + " needs a value " + spec->value_name);
    v = argv[++i];
  }
  auto& slot = values_[name];
  if (!slot.empty() && !spec->repeatable) throw usage("option --" + name + " given twice");
  slot.push_back(v);
  return i;
}

void Args::refuseStray(const std::vector<std::string>& argv, std::size_t at,
                       std::size_t max_positional) const {
  // Every argument a command does not know is an error: one ignored could be a typo'd
  // option's value or a setting the user believes taken.
  std::string why = max_positional == 0 ? "it takes options only" : "too many arguments";
  if (at > 0 && argv[at - 1].rfind("--", 0) == 0) {
    const FlagSpec* before = find(argv[at - 1].substr(2));
    if (before && before->value_name.empty()) why = argv[at - 1] + " takes no value";
  }
  throw usage("unexpected argument '" + argv[at] + "' (" + why + ")");
}

UsageError Args::usage(const std::string& problem) const {
  return UsageError("navigator " + command_ + ": " + problem + " (see navigator " + command_ +
                    " --help)");
}

const FlagSpec* Args::find(const std::string& name) const {
  for (const FlagSpec& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::required(const std::string& name) const {
  auto v = value(name);
  if (!v) throw usage("--" + name + " is required");
  return *v;
}

std::optional<double> Args::number(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  auto d = parseFiniteDouble(*v);
  if (!d) throw UsageError("option --" + name + ": '" + *v + "' is not a number");
  return d;
}

std::string Args::optionsHelp() const {
  std::ostringstream os;
  os << "Options:\n";
  for (const FlagSpec& s : specs_) {
    std::string left = "  --" + s.name + (s.value_name.empty() ? "" : " " + s.value_name);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    os << left << s.help << (s.repeatable ? " (may repeat)" : "") << '\n';
  }
  os << "  --help                    this text\n";
  return os.str();
}

std::pair<double, double> parseRange(const std::string& flag, const std::string& text) {
  const auto colon = text.find(':');
  if (colon != std::string::npos) {
    auto a = parseFiniteDouble(std::string_view(text).substr(0, colon));
    auto b = parseFiniteDouble(std::string_view(text).substr(colon + 1));
    if (a && b && *a < *b) return {*a, *b};
  }
  throw UsageError("option --" + flag + ": '" + text + "' is not A:B with A < B (seconds)");
}

}  // namespace nav::cli
