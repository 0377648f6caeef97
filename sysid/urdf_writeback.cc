#include "sysid/urdf_writeback.h"

#include <fathom/input_file.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sim/xml_escape.h"
#include "sim/xml_error.h"

namespace fathom::sysid {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLComment;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

constexpr char kGzFilename[] = "gz-sim-hydrodynamics-system";
constexpr char kGzName[] = "gz::sim::systems::Hydrodynamics";

// --- Small text helpers.

std::string FormatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round trip
  return std::string(buf, r.ptr);
}


bool IsXmlName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// XML comments cannot contain "--".
std::string CommentText(std::string c) {
  for (size_t p; (p = c.find("--")) != std::string::npos;) c.replace(p, 2, "- -");
  return " " + c + " ";
}

// gz-sim's order: added mass, linear, quadratic; each by force, then velocity
// letters. Unknown names go last, alphabetically (the map's order).
std::tuple<int, int, int, int> Rank(const std::string& n) {
  const auto at = [](char c, const char* set) {
    const char* p = c ? std::strchr(set, c) : nullptr;
    return p ? static_cast<int>(p - set) : -1;
  };
  const int i = n.empty() ? -1 : at(n[0], "xyzkmn");
  if (i >= 0) {
    if (n.size() == 5 && n.compare(1, 3, "Dot") == 0 && at(n[4], "UVWPQR") >= 0) return {0, i, at(n[4], "UVWPQR"), 0};
    if (n.size() == 2 && at(n[1], "UVWPQR") >= 0) return {1, i, at(n[1], "UVWPQR"), 0};
    if (n.size() == 6 && n.compare(2, 3, "abs") == 0 && at(n[1], "UVWPQR") >= 0 && at(n[5], "UVWPQR") >= 0)
      return {2, i, at(n[1], "UVWPQR"), at(n[5], "UVWPQR")};
  }
  return {3, 0, 0, 0};
}

// --- Where each element is in the original text.

// A start tag: `begin` is its '<', `gt` its closing '>', `close` the '<' of
// its end tag (npos when self-closing).
struct Tag {
  size_t begin = 0, name_end = 0, gt = 0, close = std::string::npos;
  std::string name;
  bool self_closing = false;
};

// The start tags of a well-formed document (tinyxml2 has accepted it) in
// document order, which is the order of its elements; comments, CDATA,
// processing instructions and the DOCTYPE are skipped, quoted attribute values
// may contain '>'. Returns false if the text does not scan as expected.
bool ScanTags(const std::string& t, std::vector<Tag>* tags) {
  std::vector<size_t> open;
  const auto skip_past = [&](size_t from, const char* end) {
    const size_t e = t.find(end, from);
    return e == std::string::npos ? e : e + std::strlen(end);
  };
  for (size_t p = t.find('<'); p != std::string::npos; p = t.find('<', p)) {
    if (t.compare(p, 4, "<!--") == 0) {
      p = skip_past(p + 4, "-->");
    } else if (t.compare(p, 9, "<![CDATA[") == 0) {
      p = skip_past(p + 9, "]]>");
    } else if (t.compare(p, 2, "<?") == 0) {
      p = skip_past(p + 2, "?>");
    } else if (t.compare(p, 2, "<!") == 0) {  // DOCTYPE, maybe with [internal subset]
      int depth = 0;
      for (++p; p < t.size() && !(t[p] == '>' && depth == 0); ++p) depth += t[p] == '[' ? 1 : t[p] == ']' ? -1 : 0;
      if (p < t.size()) ++p;
    } else if (t.compare(p, 2, "</") == 0) {
      if (open.empty()) return false;
      (*tags)[open.back()].close = p;
      open.pop_back();
      p = skip_past(p, ">");
    } else {
      Tag tag;
      tag.begin = p;
      size_t q = p + 1;
      while (q < t.size() && !std::isspace(static_cast<unsigned char>(t[q])) && t[q] != '>' && t[q] != '/') ++q;
      tag.name = t.substr(p + 1, q - p - 1);
      tag.name_end = q;
      for (char quote = 0; q < t.size(); ++q) {
        if (quote) {
          if (t[q] == quote) quote = 0;
        } else if (t[q] == '"' || t[q] == '\'') {
          quote = t[q];
        } else if (t[q] == '>') {
          break;
        }
      }
      if (q >= t.size()) return false;
      tag.gt = q;
      tag.self_closing = t[q - 1] == '/';
      if (!tag.self_closing) open.push_back(tags->size());
      tags->push_back(std::move(tag));
      p = q + 1;
    }
    if (p == std::string::npos) return false;
  }
  return open.empty();
}

void CollectElements(const XMLNode* n, std::vector<const XMLElement*>* out) {
  for (const XMLElement* e = n->FirstChildElement(); e; e = e->NextSiblingElement()) {
    out->push_back(e);
    CollectElements(e, out);
  }
}

// Replace [begin, end) of the original text by `text`.
struct Edit {
  size_t begin, end;
  std::string text;
};

// The original text with its tags located, and the edits planned on it.
class Splicer {
 public:
  Splicer(const std::string& text, const XMLDocument& doc) : text_(text) {
    eol_ = text.find("\r\n") != std::string::npos ? "\r\n" : "\n";
    std::vector<Tag> tags;
    std::vector<const XMLElement*> elements;
    CollectElements(&doc, &elements);
    ok_ = ScanTags(text, &tags) && tags.size() == elements.size();
    for (size_t i = 0; ok_ && i < tags.size(); ++i) {
      ok_ = tags[i].name == elements[i]->Name();
      tag_[elements[i]] = tags[i];
    }
  }

  bool ok() const { return ok_; }
  const Tag& TagOf(const XMLElement* e) const { return tag_.at(e); }

  size_t LineStart(size_t pos) const {
    const size_t nl = pos == 0 ? std::string::npos : text_.rfind('\n', pos - 1);
    return nl == std::string::npos ? 0 : nl + 1;
  }
  // Only spaces and tabs between the start of pos's line and pos.
  bool StartsLine(size_t pos) const {
    for (size_t i = LineStart(pos); i < pos; ++i)
      if (text_[i] != ' ' && text_[i] != '\t') return false;
    return true;
  }
  std::string Indent(size_t pos) const {
    const size_t s = LineStart(pos);
    size_t e = s;
    while (e < text_.size() && (text_[e] == ' ' || text_[e] == '\t')) ++e;
    return text_.substr(s, e - s);
  }

  // The indentation of the children of `parent`: that of its last child
  // element when it starts a line, else the parent's plus two spaces.
  std::string ChildIndent(const XMLElement* parent) const {
    const XMLElement* last = parent->LastChildElement();
    if (last && StartsLine(TagOf(last).begin)) return Indent(TagOf(last).begin);
    return Indent(TagOf(parent).begin) + "  ";
  }

  // The value range of attribute `name` in e's start tag, or {npos, npos}.
  std::pair<size_t, size_t> AttributeValue(const XMLElement* e, const std::string& name) const {
    const Tag& t = TagOf(e);
    size_t q = t.name_end;
    const auto space = [&] {
      while (q < t.gt && std::isspace(static_cast<unsigned char>(text_[q]))) ++q;
    };
    while (true) {
      space();
      const size_t n0 = q;
      while (q < t.gt && text_[q] != '=' && text_[q] != '/' && !std::isspace(static_cast<unsigned char>(text_[q]))) ++q;
      if (q == n0) return {std::string::npos, std::string::npos};
      const std::string attr = text_.substr(n0, q - n0);
      space();
      if (q >= t.gt || text_[q] != '=') return {std::string::npos, std::string::npos};
      ++q;
      space();
      if (q >= t.gt || (text_[q] != '"' && text_[q] != '\'')) return {std::string::npos, std::string::npos};
      const size_t v0 = q + 1;
      const size_t v1 = text_.find(text_[q], v0);
      if (v1 == std::string::npos || v1 > t.gt) return {std::string::npos, std::string::npos};
      if (attr == name) return {v0, v1};
      q = v1 + 1;
    }
  }

  // The edits below do nothing once the text could not be mapped (!ok()).

  // Replaces the content of e (text-only) by `text`.
  void SetText(const XMLElement* e, const std::string& text) {
    if (!ok_) return;
    const Tag& t = TagOf(e);
    if (t.self_closing)
      edits_.push_back({t.gt - 1, t.gt + 1, ">" + XmlEscape(text) + "</" + t.name + ">"});
    else
      edits_.push_back({t.gt + 1, t.close, XmlEscape(text)});
  }

  // Appends child elements (each a complete "<x>...</x>") at the end of e.
  void AppendChildren(const XMLElement* e, const std::vector<std::string>& children) {
    if (!ok_ || children.empty()) return;
    const Tag& t = TagOf(e);
    const std::string indent = ChildIndent(e);
    std::string lines;
    for (const std::string& c : children) lines += indent + c + eol_;
    if (t.self_closing) {
      edits_.push_back({t.gt - 1, t.gt + 1, ">" + eol_ + lines + Indent(t.begin) + "</" + t.name + ">"});
    } else if (StartsLine(t.close) && LineStart(t.close) > t.gt) {
      edits_.push_back({LineStart(t.close), LineStart(t.close), lines});
    } else {
      std::string inline_children;
      for (const std::string& c : children) inline_children += c;
      edits_.push_back({t.close, t.close, inline_children});
    }
  }

  // Inserts `xml` (one line, no indentation) just before e, on its own line
  // when e starts one.
  void InsertBefore(const XMLElement* e, const std::string& xml) {
    if (!ok_) return;
    const size_t b = TagOf(e).begin;
    edits_.push_back({b, b, StartsLine(b) ? xml + eol_ + Indent(b) : xml});
  }

  void SetAttribute(const XMLElement* e, const std::string& name, const std::string& value) {
    if (!ok_) return;
    const auto [v0, v1] = AttributeValue(e, name);
    if (v0 == std::string::npos) {
      ok_ = false;
      return;
    }
    edits_.push_back({v0, v1, XmlEscape(value)});
  }

  std::string Result() const {
    std::vector<Edit> edits = edits_;
    std::stable_sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.begin > b.begin; });
    std::string out = text_;
    for (const Edit& e : edits) out.replace(e.begin, e.end - e.begin, e.text);
    return out;
  }

 private:
  const std::string& text_;
  std::string eol_;
  bool ok_ = false;
  std::unordered_map<const XMLElement*, Tag> tag_;
  std::vector<Edit> edits_;
};

std::string Print(const XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// --- The URDF.

bool IsHydrodynamicsPlugin(const XMLElement* p) {
  const char* filename = p->Attribute("filename");
  const char* name = p->Attribute("name");
  return (filename && Lower(filename).find("hydrodynamics") != std::string::npos) || (name && std::string(name) == kGzName);
}

XMLElement* FindHydrodynamicsPlugin(XMLElement* robot) {
  for (XMLElement* g = robot->FirstChildElement("gazebo"); g; g = g->NextSiblingElement("gazebo"))
    for (XMLElement* p = g->FirstChildElement("plugin"); p; p = p->NextSiblingElement("plugin"))
      if (IsHydrodynamicsPlugin(p)) return p;
  return nullptr;
}

// The link that is no joint's child.
std::string RootLink(const XMLElement* robot, const std::string& file) {
  std::vector<const XMLElement*> links;
  std::vector<std::string> children;
  for (const XMLElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) links.push_back(l);
  for (const XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    if (const XMLElement* c = j->FirstChildElement("child"); c && c->Attribute("link")) children.push_back(c->Attribute("link"));
  std::vector<const XMLElement*> roots;
  for (const XMLElement* l : links)
    if (!l->Attribute("name") || std::find(children.begin(), children.end(), l->Attribute("name")) == children.end())
      roots.push_back(l);
  if (roots.size() != 1 || !roots[0]->Attribute("name"))
    throw InputError(file, roots.size() > 1 ? roots[1]->GetLineNum() : robot->GetLineNum(),
                     roots.empty() ? std::string("no root <link name=...> (every link is a joint's child, or there is none): "
                                                 "cannot create the Hydrodynamics block")
                                   : std::string("more than one root link (") + roots[0]->Attribute("name") + " and " +
                                         (roots[1]->Attribute("name") ? roots[1]->Attribute("name") : "?") +
                                         "): cannot create the Hydrodynamics block");
  return roots[0]->Attribute("name");
}

bool HasScheme(const std::string& uri) {
  const size_t colon = uri.find("://");
  if (colon == std::string::npos || colon == 0 || !std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (size_t i = 0; i < colon; ++i)
    if (!(std::isalnum(static_cast<unsigned char>(uri[i])) || uri[i] == '+' || uri[i] == '-' || uri[i] == '.'))
      return false;
  return true;
}

// The filename to write in dst for `uri` written in src, or "" to keep it.
std::string RebasedMesh(const std::string& uri, const fs::path& src_dir, const fs::path& dst_dir) {
  if (uri.empty() || HasScheme(uri)) return "";
  const fs::path p(uri);
  if (p.is_absolute()) return "";
  const fs::path target = (src_dir / p).lexically_normal();  // as sim/vehicle_model.cc resolves it
  if ((dst_dir / p).lexically_normal() == target) return "";
  fs::path rel = target.lexically_relative(dst_dir);
  std::error_code ec;
  // ".." after a symlinked folder: the relative path would name another file
  // for the operating system than for the lexical rule; an absolute path is
  // right for both.
  if (rel.empty() || (fs::exists(target, ec) && !fs::equivalent(dst_dir / rel, target, ec))) rel = target;
  return rel.generic_string();
}


}  // namespace

void WriteIdentifiedUrdf(const std::string& src_urdf, const std::string& dst_urdf,
                         const std::map<std::string, double>& values, const std::string& comment) {
  for (const auto& [key, value] : values) {
    if (!IsXmlName(key)) throw std::invalid_argument("WriteIdentifiedUrdf: '" + key + "' is not a coefficient name");
    if (!std::isfinite(value))
      throw std::invalid_argument("WriteIdentifiedUrdf: " + key + " = " + FormatDouble(value) + " is not finite");
  }
  if (src_urdf.empty() || dst_urdf.empty())
    throw InputError(std::string(src_urdf.empty() ? "the source" : "the output") + " model path is empty");
  std::error_code ea, eb;
  const fs::path src = fs::absolute(src_urdf, ea).lexically_normal();
  const fs::path dst = fs::absolute(dst_urdf, eb).lexically_normal();
  if (ea || eb) throw InputError((ea ? src_urdf : dst_urdf), 0, "cannot resolve the path: " + (ea ? ea : eb).message());
  const std::string file = src.string();
  {
    std::error_code e1, e2, e3;
    const fs::path cs = fs::weakly_canonical(src, e1), cd = fs::weakly_canonical(dst, e2);
    if ((!e1 && !e2 && cs == cd) || src == dst || (fs::exists(dst, e3) && fs::equivalent(src, dst, e3)))
      throw InputError(dst.string(), 0, "is the source model itself: write the identified model to another file");
  }

  std::string text;
  const std::string problem = ReadInputFile(file, kModelFile, &text);
  if (!problem.empty()) throw InputError(file, 0, problem);
  XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(file, doc.ErrorLineNum(), XmlErrorMessage(doc));
  XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    throw InputError(file, robot ? robot->GetLineNum() : 0, "expected a URDF <robot> root element");

  // Edits go both to the DOM (the reference) and, as text splices, to the
  // original text (which keeps its layout). The spliced text is used when it
  // parses to the same document as the DOM, else the DOM is printed.
  Splicer splice(text, doc);
  const std::string comment_xml = comment.empty() ? "" : "<!--" + CommentText(comment) + "-->";

  std::vector<std::string> missing;
  for (const auto& kv : values) missing.push_back(kv.first);
  std::stable_sort(missing.begin(), missing.end(),
                   [](const std::string& a, const std::string& b) { return Rank(a) < Rank(b); });

  if (XMLElement* plugin = FindHydrodynamicsPlugin(robot)) {
    std::vector<std::string> appended;
    for (const std::string& key : missing) {
      std::vector<XMLElement*> found;
      for (XMLElement* e = plugin->FirstChildElement(key.c_str()); e; e = e->NextSiblingElement(key.c_str()))
        found.push_back(e);
      if (found.size() > 1)
        throw InputError(file, found[1]->GetLineNum(),
                         "the Hydrodynamics block has <" + key + "> twice (also line " +
                             std::to_string(found[0]->GetLineNum()) + "): keep one");
      const std::string v = FormatDouble(values.at(key));
      if (found.empty()) {
        appended.push_back(key);
      } else {
        splice.SetText(found[0], v);
        while (found[0]->FirstChild()) found[0]->DeleteChild(found[0]->FirstChild());
        found[0]->SetText(v.c_str());
      }
    }
    // The splicer knows the original elements only: plan before adding any.
    std::vector<std::string> appended_xml;
    for (const std::string& key : appended)
      appended_xml.push_back("<" + key + ">" + FormatDouble(values.at(key)) + "</" + key + ">");
    splice.AppendChildren(plugin, appended_xml);
    for (const std::string& key : appended) {
      XMLElement* e = doc.NewElement(key.c_str());
      e->SetText(FormatDouble(values.at(key)).c_str());
      plugin->InsertEndChild(e);
    }
    if (!comment_xml.empty()) {
      splice.InsertBefore(plugin, comment_xml);
      XMLComment* c = doc.NewComment(CommentText(comment).c_str());
      if (XMLNode* prev = plugin->PreviousSibling())
        plugin->Parent()->InsertAfterChild(prev, c);
      else
        plugin->Parent()->InsertFirstChild(c);
    }
  } else {
    const std::string root = RootLink(robot, file);
    XMLElement* gazebo = doc.NewElement("gazebo");
    if (!comment_xml.empty()) gazebo->InsertEndChild(doc.NewComment(CommentText(comment).c_str()));
    XMLElement* created = doc.NewElement("plugin");
    created->SetAttribute("filename", kGzFilename);
    created->SetAttribute("name", kGzName);
    gazebo->InsertEndChild(created);
    XMLElement* link_name = doc.NewElement("link_name");
    link_name->SetText(root.c_str());
    created->InsertEndChild(link_name);
    for (const std::string& key : missing) {
      XMLElement* e = doc.NewElement(key.c_str());
      e->SetText(FormatDouble(values.at(key)).c_str());
      created->InsertEndChild(e);
    }
    if (splice.ok()) {
      const std::string ind = splice.ChildIndent(robot);
      const std::string robot_ind = splice.Indent(splice.TagOf(robot).begin);
      const std::string step = ind.size() > robot_ind.size() && ind.compare(0, robot_ind.size(), robot_ind) == 0
                                   ? ind.substr(robot_ind.size())
                                   : std::string("  ");
      std::vector<std::string> lines = {"<gazebo>"};
      if (!comment_xml.empty()) lines.push_back(step + comment_xml);
      lines.push_back(step + "<plugin filename=\"" + std::string(kGzFilename) + "\" name=\"" + kGzName + "\">");
      lines.push_back(step + step + "<link_name>" + XmlEscape(root) + "</link_name>");
      for (const std::string& key : missing)
        lines.push_back(step + step + "<" + key + ">" + FormatDouble(values.at(key)) + "</" + key + ">");
      lines.push_back(step + "</plugin>");
      lines.push_back("</gazebo>");
      // Splicing the block as one "child" line per line of it.
      splice.AppendChildren(robot, lines);
    }
    robot->InsertEndChild(gazebo);
  }

  // Mesh paths relative to the URDF's folder now have to be relative to dst's.
  for (XMLElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link"))
    for (const char* kind : {"visual", "collision"})
      for (XMLElement* s = link->FirstChildElement(kind); s; s = s->NextSiblingElement(kind))
        for (XMLElement* g = s->FirstChildElement("geometry"); g; g = g->NextSiblingElement("geometry"))
          for (XMLElement* m = g->FirstChildElement("mesh"); m; m = m->NextSiblingElement("mesh")) {
            const char* filename = m->Attribute("filename");
            if (!filename) continue;
            const std::string rebased = RebasedMesh(filename, src.parent_path(), dst.parent_path());
            if (rebased.empty()) continue;
            splice.SetAttribute(m, "filename", rebased);
            m->SetAttribute("filename", rebased.c_str());
          }

  std::string out = Print(doc);
  if (splice.ok()) {
    const std::string spliced = splice.Result();
    XMLDocument check;
    if (check.Parse(spliced.data(), spliced.size()) == tinyxml2::XML_SUCCESS && Print(check) == out) out = spliced;
  }
  WriteFileAtomically(dst, out);
}

}  // namespace fathom::sysid
