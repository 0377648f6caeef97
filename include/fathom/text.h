// Reading numbers and suggesting names in user input: one rule for the whole
// of fathom (world files, plugin parameters, the command line), so a value
// that one place accepts is never refused by another.
//
//   number:   optional surrounding whitespace (space, tab, CR, LF), then one
//             decimal number, [+-] digits [. digits] [(e|E) [+-] digits] (or
//             with the digits only after the point: ".5"), that is finite
//             ("1", "-2.5e3", " 3 "); nothing else: strtod's hexadecimal
//             floats ("0x1p-10"), "inf", "infinity" and "nan" (in any case)
//             and a value that overflows ("1e999") are not numbers.
//   integer:  a number as above that is a whole value within +-2^31.
//   numbers:  numbers separated by whitespace ("0 0 5"), each as above.
//   DidYouMean: the closest candidate by case-insensitive edit distance, if it
//             is within max(2, |word|/3) edits; else the candidates when they
//             are few; else nothing.
// And writing times for people (summary.json, messages; logs keep exact doubles):
//   GridTime(k, dt): the time of physics step k, k dt, as the double nearest
//             the decimal k dt when dt is a decimal of at most 9 places (7135
//             steps of 0.01 s give 71.35, not 71.35000000000001); else k * dt.
//   OnGrid(t, dt):   GridTime of the step nearest t.
//   RoundDuration(s): a measured duration to the microsecond (0.3, not
//             0.30000000000000004); non-finite values unchanged.
#ifndef FATHOM_TEXT_H_
#define FATHOM_TEXT_H_

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace fathom {

inline double GridTime(unsigned long long k, double dt) {
  double scale = 1.0;
  for (int d = 0; d <= 9; ++d, scale *= 10.0) {
    const double m = std::round(dt * scale);
    if (m >= 1.0 && std::fabs(m / scale - dt) <= 1e-12 * dt) {
      const double km = static_cast<double>(k) * m;  // exact below 2^53
      return km < 9007199254740992.0 ? km / scale : static_cast<double>(k) * dt;
    }
  }
  return static_cast<double>(k) * dt;
}
inline double OnGrid(double t, double dt) {
  if (!(dt > 0) || !std::isfinite(t) || t < 0) return t;
  return GridTime(static_cast<unsigned long long>(std::llround(t / dt)), dt);
}
inline double RoundDuration(double s) {
  return std::isfinite(s) && std::fabs(s) < 1e9 ? std::round(s * 1e6) / 1e6 : s;
}

inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The length of the decimal number at the start of `s` (the grammar above,
// without the whitespace), or 0 when `s` does not start with one.
inline size_t DecimalNumberLength(const char* s) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  size_t i = 0;
  if (s[i] == '+' || s[i] == '-') ++i;
  size_t digits = 0;
  while (digit(s[i])) ++i, ++digits;
  if (s[i] == '.') {
    ++i;
    while (digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1;
    if (s[j] == '+' || s[j] == '-') ++j;
    if (!digit(s[j])) return 0;  // "1e", "1e+": not a number
    while (digit(s[j])) ++j;
    i = j;
  }
  return i;
}

// One number (see above). Returns false, leaving *out alone, otherwise.
inline bool ParseNumber(const std::string& s, double* out) {
  const char* b = s.c_str();
  while (IsBlank(*b)) ++b;
  const size_t n = DecimalNumberLength(b);
  if (n == 0) return false;
  const char* e = b + n;
  while (IsBlank(*e)) ++e;
  if (static_cast<size_t>(e - s.c_str()) != s.size()) return false;  // more text (or a NUL) follows
  char* end = nullptr;
  const double v = std::strtod(b, &end);
  if (end != b + n || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// A whole number within +-2^31 (see above).
inline bool ParseInteger(const std::string& s, long* out) {
  double v = 0.0;
  if (!ParseNumber(s, &v) || v != std::floor(v) || std::fabs(v) > 2147483647.0) return false;
  *out = static_cast<long>(v);
  return true;
}

// Whitespace-separated numbers; false if any token is not a number. An empty
// or blank string gives an empty list (callers decide whether that is allowed).
inline bool ParseNumbers(const std::string& s, std::vector<double>* out) {
  out->clear();
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsBlank(s[i])) ++i;
    if (i == s.size()) break;
    size_t j = i;
    while (j < s.size() && !IsBlank(s[j])) ++j;
    double v = 0.0;
    if (!ParseNumber(s.substr(i, j - i), &v)) return false;
    out->push_back(v);
    i = j;
  }
  return true;
}

// Levenshtein distance, case-insensitive.
inline int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// "'a', 'b' or 'c'"
inline std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string s;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) s += (i + 1 == choices.size()) ? " or " : ", ";
    s += "'" + choices[i] + "'";
  }
  return s;
}

// " (did you mean 'x'?)", " (expected one of 'a', 'b' or 'c')" or "" (see above).
inline std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const std::string& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  if (!best.empty() && best_d <= limit) return " (did you mean '" + best + "'?)";
  if (!candidates.empty() && candidates.size() <= 12) return " (expected one of " + JoinChoices(candidates) + ")";
  return "";
}

}  // namespace fathom

#endif  // FATHOM_TEXT_H_
