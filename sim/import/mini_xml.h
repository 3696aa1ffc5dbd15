#pragma once
// A small XML reader for SDF files: elements, attributes, text, comments, CDATA and the
// five predefined entities. No DTDs, namespaces or encodings other than UTF-8.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::sim {

// One XML element with its children in document order.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // concatenated character data directly inside this element
  int line = 0;      // 1-based line of the start tag
  std::vector<std::unique_ptr<XmlElement>> children;

  // The first child with this name, or nullptr.
  const XmlElement* Child(const std::string& child_name) const;
  // All children with this name, in order.
  std::vector<const XmlElement*> Children(const std::string& child_name) const;
  // The attribute's value, or `fallback` when absent.
  std::string Attribute(const std::string& key, const std::string& fallback = "") const;
};

// Parses a document and returns its root element; errors name `source_name` and the line.
core::StatusOr<std::unique_ptr<XmlElement>> ParseXml(const std::string& text,
                                                     const std::string& source_name);

}  // namespace exomap::sim
