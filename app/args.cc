#include "app/args.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "sim/error.h"
#include <fathom/text.h>

namespace fathom {

ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs) {
  ParsedArgs out;
  std::vector<std::string> names;
  for (const OptionSpec& s : specs) names.push_back("--" + s.name);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a.compare(0, 2, "--") != 0 || a == "--") {
      if (a.size() > 1 && a[0] == '-' && a != "-")
        throw InputError("unknown option '" + a + "'" + DidYouMean(a, names));
      out.positionals.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& s : specs)
      if (s.name == name) spec = &s;
    if (!spec) throw InputError("unknown option '--" + name + "'" + DidYouMean("--" + name, names));
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= args.size()) throw InputError("option --" + name + " needs a value");
      value = args[++i];
    } else if (!spec->takes_value && inline_value) {
      throw InputError("option --" + name + " takes no value");
    }
    if (!spec->repeatable && out.values.count(name)) throw InputError("option --" + name + " given twice");
    out.values[name].push_back(value);
  }
  return out;
}

std::string OptionsHelp(const std::vector<OptionSpec>& specs) {
  std::string s;
  for (const OptionSpec& o : specs) {
    std::string left = "  --" + o.name + (o.takes_value ? " V" : "");
    left.resize(std::max<size_t>(left.size() + 2, 26), ' ');
    s += left + o.help + "\n";
  }
  return s;
}

namespace {
// 0.05, 1e+06, 64: the shortest form, as the bounds are written in the code.
std::string FormatNumber(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

double ParseOptionNumber(const std::string& option, const std::string& value, double lo, double hi, bool lo_open) {
  double v = 0.0;
  if (!ParseNumber(value, &v) || v < lo || v > hi || (lo_open && v == lo)) {
    std::string range;
    if (lo == 0.0 && std::isinf(hi))
      range = lo_open ? "a positive number" : "a non-negative number";
    else
      range = std::string("a number in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    throw InputError("option --" + option + ": expected " + range + ", got '" + value + "'");
  }
  return v;
}

double ParsePositiveSeconds(const std::string& option, const std::string& value) {
  double v = 0.0;
  if (!ParseNumber(value, &v) || v <= 0)
    throw InputError("option --" + option + ": expected a positive number of seconds, got '" + value + "'");
  return v;
}

unsigned long long ParseSeed(const std::string& value) {
  if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 19)
    throw InputError("option --seed: expected a non-negative integer, got '" + value + "'");
  return std::strtoull(value.c_str(), nullptr, 10);
}

}  // namespace fathom
