// A small command-line parser: long options with values, flags, repeatable
// options and positionals, with errors that say what was expected. Written here
// rather than taken from CLI11 because fathom's errors must carry exit code 2
// and its own wording; it is 80 lines.
#ifndef FATHOM_APP_ARGS_H_
#define FATHOM_APP_ARGS_H_

#include <map>
#include <string>
#include <vector>

namespace fathom {

struct OptionSpec {
  std::string name;  // without "--"
  bool takes_value;
  bool repeatable;
  std::string help;
};

struct ParsedArgs {
  std::vector<std::string> positionals;
  std::map<std::string, std::vector<std::string>> values;  // option -> values ("" for flags)
  bool Has(const std::string& o) const { return values.count(o) > 0; }
  std::string Get(const std::string& o, const std::string& def = "") const {
    auto it = values.find(o);
    return it == values.end() || it->second.empty() ? def : it->second.back();
  }
};

// Throws InputError on an unknown option, a missing value or a repeated one.
ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs);
std::string OptionsHelp(const std::vector<OptionSpec>& specs);

// --option's number (fathom::ParseNumber's rule) within [lo, hi] (lo itself
// excluded when lo_open). Throws InputError naming the option and the range.
double ParseOptionNumber(const std::string& option, const std::string& value, double lo, double hi,
                         bool lo_open = false);
double ParsePositiveSeconds(const std::string& option, const std::string& value);
unsigned long long ParseSeed(const std::string& value);

}  // namespace fathom

#endif  // FATHOM_APP_ARGS_H_
