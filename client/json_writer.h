// Builds one compact JSON text by appending values in order, for the CLI's --json output.
//
// The writer inserts commas and checks nothing else: callers pair Begin/End calls and put a
// Key before every value inside an object. Strings are escaped per RFC 8259; bytes that are not
// valid UTF-8 become U+FFFD, so the output is always valid UTF-8. Non-finite doubles (which JSON
// cannot represent) are written as null. Not thread-safe.
#ifndef MOTIONQ_CLIENT_JSON_WRITER_H_
#define MOTIONQ_CLIENT_JSON_WRITER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace motionq::client {

// Appends `text` to `out` as a quoted, escaped JSON string.
void AppendJsonString(absl::string_view text, std::string& out);

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(absl::string_view key);
  JsonWriter& String(absl::string_view value);
  JsonWriter& Int(int64_t value);
  JsonWriter& Uint(uint64_t value);
  // Shortest text that reads back as the same double.
  JsonWriter& Double(double value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();

  const std::string& text() const { return text_; }

 private:
  // Writes the separator a new value needs at the current position.
  void BeforeValue();

  std::string text_;
  // One entry per open container: whether it already holds an element.
  std::vector<bool> has_element_;
  bool after_key_ = false;
};

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_JSON_WRITER_H_
