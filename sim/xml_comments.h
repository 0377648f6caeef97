// XML comments that strict parsers refuse. The XML 1.0 grammar (section 2.5)
// forbids "--" inside a comment and a comment ending in "--->"; tinyxml2
// accepts both, libxml2, Python's ElementTree and browsers do not. fathom
// refuses them in world files so a world that loads here loads everywhere.
#ifndef FATHOM_SIM_XML_COMMENTS_H_
#define FATHOM_SIM_XML_COMMENTS_H_

#include <string>

namespace fathom {

// The 1-based line of the first "--" inside a comment of `xml`, or 0. CDATA
// sections and processing instructions are skipped (their text is not markup).
// An unterminated comment is left to the XML parser to report.
inline int FindDoubleHyphenInComment(const std::string& xml) {
  int line = 1;
  size_t i = 0;
  const auto advance_to = [&](size_t j) {
    for (; i < j && i < xml.size(); ++i)
      if (xml[i] == '\n') ++line;
  };
  while (i < xml.size()) {
    const size_t lt = xml.find('<', i);
    if (lt == std::string::npos) break;
    advance_to(lt);
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      const size_t end = xml.find("]]>", i + 9);
      if (end == std::string::npos) return 0;
      advance_to(end + 3);
    } else if (xml.compare(i, 2, "<?") == 0) {
      const size_t end = xml.find("?>", i + 2);
      if (end == std::string::npos) return 0;
      advance_to(end + 2);
    } else if (xml.compare(i, 4, "<!--") == 0) {
      const size_t body = i + 4;
      const size_t end = xml.find("-->", body);
      if (end == std::string::npos) return 0;
      // "--" anywhere in the body, or a body ending in '-' ("--->").
      size_t bad = xml.find("--", body);
      if (bad >= end) bad = (end > body && xml[end - 1] == '-') ? end - 1 : std::string::npos;
      if (bad != std::string::npos) {
        advance_to(bad);
        return line;
      }
      advance_to(end + 3);
    } else {
      advance_to(i + 1);
    }
  }
  return 0;
}

}  // namespace fathom

#endif  // FATHOM_SIM_XML_COMMENTS_H_
