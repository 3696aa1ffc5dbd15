#include "sim/import/mini_xml.h"

#include <cctype>

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::Status;

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
         c == ':';
}

// A recursive-descent reader over the whole text.
class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  core::StatusOr<std::unique_ptr<XmlElement>> Document() {
    std::unique_ptr<XmlElement> root;
    while (true) {
      EXOMAP_RETURN_IF_ERROR(SkipMisc());
      if (pos_ >= s_.size()) break;
      if (s_[pos_] != '<') return Error("text outside the root element");
      if (root) return Error("a second root element <" + PeekName() + ">");
      auto el = Element(0);
      if (!el.ok()) return el.status();
      root = std::move(*el);
    }
    if (!root) return Error("no root element");
    return root;
  }

 private:
  Status Error(const std::string& what) const {
    return InvalidArgument(source_ + ":" + std::to_string(line_) + ": " + what);
  }

  bool StartsWith(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }

  void Advance(size_t n) {
    for (size_t i = 0; i < n && pos_ < s_.size(); ++i) line_ += s_[pos_++] == '\n';
  }

  // Skips up to and including `end`; false when the text ends first.
  bool SkipPast(const std::string& end) {
    const size_t e = s_.find(end, pos_);
    if (e == std::string::npos) return false;
    Advance(e + end.size() - pos_);
    return true;
  }

  // Whitespace, comments, <?...?> and <!DOCTYPE ...> between elements.
  Status SkipMisc() {
    while (pos_ < s_.size()) {
      if (std::isspace(static_cast<unsigned char>(s_[pos_]))) {
        Advance(1);
      } else if (StartsWith("<!--")) {
        if (!SkipPast("-->")) return Error("unterminated comment");
      } else if (StartsWith("<?")) {
        if (!SkipPast("?>")) return Error("unterminated <? ... ?>");
      } else if (StartsWith("<!DOCTYPE")) {
        if (!SkipPast(">")) return Error("unterminated <!DOCTYPE");
      } else {
        break;
      }
    }
    return Status::Ok();
  }

  std::string PeekName() const {
    size_t p = pos_ + 1;
    while (p < s_.size() && IsNameChar(s_[p])) ++p;
    return s_.substr(pos_ + 1, p - pos_ - 1);
  }

  std::string Name() {
    const size_t start = pos_;
    while (pos_ < s_.size() && IsNameChar(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }

  void SkipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) Advance(1);
  }

  // Decodes the predefined entities and numeric character references (ASCII range).
  core::StatusOr<std::string> Decode(const std::string& raw) const {
    std::string out;
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const size_t semi = raw.find(';', i);
      if (semi == std::string::npos) return Error("'&' without ';'");
      const std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() > 1 && ent[0] == '#') {
        const long v = ent[1] == 'x' ? std::strtol(ent.c_str() + 2, nullptr, 16)
                                     : std::strtol(ent.c_str() + 1, nullptr, 10);
        if (v <= 0 || v > 127) return Error("unsupported character reference &" + ent + ";");
        out += static_cast<char>(v);
      } else {
        return Error("unknown entity &" + ent + ";");
      }
      i = semi;
    }
    return out;
  }

  Status Attributes(XmlElement* el) {
    while (true) {
      SkipSpace();
      if (pos_ >= s_.size()) return Error("unterminated start tag <" + el->name + ">");
      if (s_[pos_] == '>' || StartsWith("/>")) return Status::Ok();
      const std::string key = Name();
      if (key.empty()) return Error("bad character in tag <" + el->name + ">");
      SkipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '=') return Error("attribute '" + key + "' lacks '='");
      Advance(1);
      SkipSpace();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) {
        return Error("attribute '" + key + "' value must be quoted");
      }
      const char q = s_[pos_];
      const size_t end = s_.find(q, pos_ + 1);
      if (end == std::string::npos) return Error("unterminated value of attribute '" + key + "'");
      auto v = Decode(s_.substr(pos_ + 1, end - pos_ - 1));
      if (!v.ok()) return v.status();
      el->attributes[key] = *v;
      Advance(end + 1 - pos_);
    }
  }

  core::StatusOr<std::unique_ptr<XmlElement>> Element(int depth) {
    if (depth > 200) return Error("elements nested too deeply");
    auto el = std::make_unique<XmlElement>();
    el->line = line_;
    Advance(1);  // '<'
    el->name = Name();
    if (el->name.empty()) return Error("expected an element name after '<'");
    EXOMAP_RETURN_IF_ERROR(Attributes(el.get()));
    if (StartsWith("/>")) {
      Advance(2);
      return el;
    }
    Advance(1);  // '>'
    while (true) {
      if (pos_ >= s_.size()) {
        return Error("<" + el->name + "> opened on line " + std::to_string(el->line) +
                     " is never closed");
      }
      if (StartsWith("<!--")) {
        if (!SkipPast("-->")) return Error("unterminated comment");
      } else if (StartsWith("<![CDATA[")) {
        const size_t e = s_.find("]]>", pos_);
        if (e == std::string::npos) return Error("unterminated CDATA");
        el->text += s_.substr(pos_ + 9, e - pos_ - 9);
        Advance(e + 3 - pos_);
      } else if (StartsWith("</")) {
        Advance(2);
        const std::string close = Name();
        SkipSpace();
        if (close != el->name || pos_ >= s_.size() || s_[pos_] != '>') {
          return Error("</" + close + "> does not close <" + el->name + "> opened on line " +
                       std::to_string(el->line));
        }
        Advance(1);
        return el;
      } else if (s_[pos_] == '<') {
        auto child = Element(depth + 1);
        if (!child.ok()) return child.status();
        el->children.push_back(std::move(*child));
      } else {
        const size_t e = s_.find('<', pos_);
        const size_t end = e == std::string::npos ? s_.size() : e;
        auto t = Decode(s_.substr(pos_, end - pos_));
        if (!t.ok()) return t.status();
        el->text += *t;
        Advance(end - pos_);
      }
    }
  }

  const std::string& s_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

const XmlElement* XmlElement::Child(const std::string& child_name) const {
  for (const auto& c : children) {
    if (c->name == child_name) return c.get();
  }
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::Children(const std::string& child_name) const {
  std::vector<const XmlElement*> out;
  for (const auto& c : children) {
    if (c->name == child_name) out.push_back(c.get());
  }
  return out;
}

std::string XmlElement::Attribute(const std::string& key, const std::string& fallback) const {
  auto it = attributes.find(key);
  return it == attributes.end() ? fallback : it->second;
}

core::StatusOr<std::unique_ptr<XmlElement>> ParseXml(const std::string& text,
                                                     const std::string& source_name) {
  Reader reader(text, source_name);
  return reader.Document();
}

}  // namespace exomap::sim
