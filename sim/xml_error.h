// A readable message for a tinyxml2 parse error: "malformed XML (mismatched
// element): XMLElement name=log" rather than tinyxml2's raw ErrorStr.
#ifndef FATHOM_SIM_XML_ERROR_H_
#define FATHOM_SIM_XML_ERROR_H_

#include <tinyxml2.h>

#include <cctype>
#include <string>

namespace fathom {

inline std::string XmlErrorMessage(const tinyxml2::XMLDocument& doc) {
  std::string kind = doc.ErrorName() ? doc.ErrorName() : "XML_ERROR";
  if (kind.rfind("XML_ERROR_", 0) == 0) kind = kind.substr(10);
  for (char& c : kind) c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string detail = doc.ErrorStr() ? doc.ErrorStr() : "";
  const size_t colon = detail.find(": ");
  detail = colon == std::string::npos ? "" : detail.substr(colon + 2);
  if (doc.ErrorID() == tinyxml2::XML_ERROR_MISMATCHED_ELEMENT && detail.rfind("XMLElement name=", 0) == 0)
    return "malformed XML: <" + detail.substr(16) + "> opened here is not closed, or closed by another end tag";
  return "malformed XML (" + kind + ")" + (detail.empty() ? "" : ": " + detail);
}

}  // namespace fathom

#endif  // FATHOM_SIM_XML_ERROR_H_
