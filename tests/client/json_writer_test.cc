#include "client/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/client/cli_test_util.h"

namespace motionq::client {
namespace {

std::string Escaped(absl::string_view text) {
  std::string out;
  AppendJsonString(text, out);
  return out;
}

TEST(JsonWriterTest, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(Escaped("plain"), "\"plain\"");
  EXPECT_EQ(Escaped("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(Escaped("\n\r\t\b\f"), "\"\\n\\r\\t\\b\\f\"");
  EXPECT_EQ(Escaped(std::string("\x01\x1f\0", 3)), "\"\\u0001\\u001f\\u0000\"");
  EXPECT_EQ(Escaped("/\x7f"), "\"/\x7f\"");
}

TEST(JsonWriterTest, KeepsValidUtf8AndReplacesInvalidBytes) {
  EXPECT_EQ(Escaped("Gehen \xC3\xBC \xE2\x82\xAC \xF0\x9F\x98\x80"),
            "\"Gehen \xC3\xBC \xE2\x82\xAC \xF0\x9F\x98\x80\"");
  // A lone continuation byte, a truncated sequence, an overlong '/', a UTF-16 surrogate.
  EXPECT_EQ(Escaped("a\x80z"), "\"a\xEF\xBF\xBDz\"");
  EXPECT_EQ(Escaped("a\xE2\x82"), "\"a\xEF\xBF\xBD\xEF\xBF\xBD\"");
  EXPECT_EQ(Escaped("\xC0\xAF"), "\"\xEF\xBF\xBD\xEF\xBF\xBD\"");
  EXPECT_EQ(Escaped("\xED\xA0\x80"), "\"\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD\"");
}

TEST(JsonWriterTest, PlacesCommasBetweenMembersAndElements) {
  JsonWriter json;
  json.BeginObject()
      .Key("id")
      .Int(-3)
      .Key("n")
      .Uint(18446744073709551615u)
      .Key("list")
      .BeginArray()
      .Int(1)
      .BeginObject()
      .EndObject()
      .BeginArray()
      .EndArray()
      .Null()
      .EndArray()
      .Key("ok")
      .Bool(true)
      .Key("no")
      .Bool(false)
      .EndObject();
  EXPECT_EQ(json.text(),
            "{\"id\":-3,\"n\":18446744073709551615,\"list\":[1,{},[],null],\"ok\":true,"
            "\"no\":false}");
}

TEST(JsonWriterTest, DoublesRoundTripAndNonFiniteBecomesNull) {
  JsonWriter json;
  json.BeginArray()
      .Double(0.1)
      .Double(1.0 / 3)
      .Double(0)
      .Double(1e300)
      .Double(std::nan(""))
      .Double(std::numeric_limits<double>::infinity())
      .EndArray();
  const google::protobuf::Value value = testing::ParseJson(json.text());
  ASSERT_EQ(value.list_value().values_size(), 6);
  EXPECT_EQ(value.list_value().values(0).number_value(), 0.1);
  EXPECT_EQ(value.list_value().values(1).number_value(), 1.0 / 3);
  EXPECT_EQ(value.list_value().values(3).number_value(), 1e300);
  EXPECT_TRUE(value.list_value().values(4).has_null_value());
  EXPECT_TRUE(value.list_value().values(5).has_null_value());
}

TEST(JsonWriterTest, OutputParsesBackToTheSameStrings) {
  const std::string nasty = "q\"uote\\ \n\t\x01 \xC3\xA9";
  JsonWriter json;
  json.BeginObject().Key(nasty).String(nasty).EndObject();
  const google::protobuf::Value value = testing::ParseJson(json.text());
  EXPECT_EQ(testing::Member(value, nasty).string_value(), nasty);
}

}  // namespace
}  // namespace motionq::client
