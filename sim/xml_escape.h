// Escaping text for XML attribute values and element content (& < > " ').
#ifndef FATHOM_SIM_XML_ESCAPE_H_
#define FATHOM_SIM_XML_ESCAPE_H_

#include <string>

namespace fathom {

inline std::string XmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace fathom

#endif  // FATHOM_SIM_XML_ESCAPE_H_
