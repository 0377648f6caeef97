// "Did you mean ...?" for near-miss names in user input.
#ifndef FATHOM_SIM_SUGGEST_H_
#define FATHOM_SIM_SUGGEST_H_

#include <string>
#include <vector>

namespace fathom {

// Levenshtein distance, case-insensitive.
int EditDistance(const std::string& a, const std::string& b);

// " (did you mean 'x'?)" for the closest candidate within a small distance,
// else "". Also lists the candidates when there are few and none is close.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

// "'a', 'b' or 'c'"
std::string JoinChoices(const std::vector<std::string>& choices);

}  // namespace fathom

#endif  // FATHOM_SIM_SUGGEST_H_
