#include "tests/client/svg_test_util.h"

#include <sstream>

namespace motionq::client::testing {
namespace {

void Collect(const tinyxml2::XMLElement* element,
             const std::function<bool(const tinyxml2::XMLElement&)>& keep,
             std::vector<const tinyxml2::XMLElement*>& found) {
  if (keep(*element)) found.push_back(element);
  for (const tinyxml2::XMLElement* child = element->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    Collect(child, keep, found);
  }
}

}  // namespace

std::vector<const tinyxml2::XMLElement*> FindElements(
    const tinyxml2::XMLElement* root,
    const std::function<bool(const tinyxml2::XMLElement&)>& keep) {
  std::vector<const tinyxml2::XMLElement*> found;
  if (root != nullptr) Collect(root, keep, found);
  return found;
}

std::vector<const tinyxml2::XMLElement*> FindByClass(const tinyxml2::XMLElement* root,
                                                     const std::string& tag,
                                                     const std::string& css_class) {
  return FindElements(root, [&](const tinyxml2::XMLElement& element) {
    if (tag != element.Name()) return false;
    const char* classes = element.Attribute("class");
    if (classes == nullptr) return false;
    std::istringstream words(classes);
    for (std::string word; words >> word;) {
      if (word == css_class) return true;
    }
    return false;
  });
}

}  // namespace motionq::client::testing
