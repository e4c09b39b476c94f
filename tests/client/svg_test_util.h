// Reading the client's SVG pictures back with a real XML parser (tinyxml2) in tests.
#ifndef MOTIONQ_TESTS_CLIENT_SVG_TEST_UTIL_H_
#define MOTIONQ_TESTS_CLIENT_SVG_TEST_UTIL_H_

#include <tinyxml2.h>

#include <functional>
#include <string>
#include <vector>

namespace motionq::client::testing {

// Every element under `root` (itself included), depth first, for which `keep` is true.
std::vector<const tinyxml2::XMLElement*> FindElements(
    const tinyxml2::XMLElement* root, const std::function<bool(const tinyxml2::XMLElement&)>& keep);

// Elements named `tag` whose class attribute contains the word `css_class`.
std::vector<const tinyxml2::XMLElement*> FindByClass(const tinyxml2::XMLElement* root,
                                                     const std::string& tag,
                                                     const std::string& css_class);

}  // namespace motionq::client::testing

#endif  // MOTIONQ_TESTS_CLIENT_SVG_TEST_UTIL_H_
