#include "json_writer.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "json_reader.hpp"

namespace pmc::cli {
namespace {

template <typename Write>
std::string compact_json(Write write) {
    std::ostringstream out;
    JsonWriter json(out, JsonStyle::compact);
    write(json);
    EXPECT_TRUE(json.done());
    return out.str();
}

TEST(JsonWriter, WritesNestedObjectsAndArrays) {
    const std::string text = compact_json([](JsonWriter& json) {
        json.begin_object();
        json.field("name", "torus");
        json.field("count", 3);
        json.field("big", std::uint64_t{18446744073709551615ull});
        json.field("negative", std::int64_t{-42});
        json.field("yes", true);
        json.field("no", false);
        json.key("nothing");
        json.null();
        json.key("list");
        json.begin_array();
        json.value(1);
        json.begin_object();
        json.end_object();
        json.begin_array();
        json.end_array();
        json.end_array();
        json.end_object();
    });
    EXPECT_EQ(text, R"({"name":"torus","count":3,"big":18446744073709551615,"negative":-42,)"
                    R"("yes":true,"no":false,"nothing":null,"list":[1,{},[]]})");
}

TEST(JsonWriter, EscapesQuotesBackslashesAndControlCharacters) {
    EXPECT_EQ(json_quote("a\"b\\c/d"), R"("a\"b\\c/d")");
    EXPECT_EQ(json_quote("\b\f\n\r\t"), R"("\b\f\n\r\t")");
    EXPECT_EQ(json_quote(std::string("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\x7f\"");
    EXPECT_EQ(json_quote(std::string("nul\0byte", 8)), R"("nul\u0000byte")");
}

TEST(JsonWriter, KeepsValidUtf8AndReplacesInvalidBytes) {
    EXPECT_EQ(json_quote("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
              "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
    EXPECT_EQ(json_quote("\xff"), R"("\ufffd")");
    EXPECT_EQ(json_quote("\xc3"), R"("\ufffd")");                      // truncated sequence
    EXPECT_EQ(json_quote("\xc0\xaf"), R"("\ufffd\ufffd")");            // overlong '/'
    EXPECT_EQ(json_quote("\xed\xa0\x80"), R"("\ufffd\ufffd\ufffd")");  // a surrogate
}

TEST(JsonWriter, EscapesKeysToo) {
    const std::string text = compact_json([](JsonWriter& json) {
        json.begin_object();
        json.field("a\"b\n", 1);
        json.end_object();
    });
    EXPECT_EQ(text, R"({"a\"b\n":1})");
}

TEST(JsonWriter, WritesDoublesExactlyAndNonFiniteAsNull) {
    const double third = 1.0 / 3.0;
    const std::string text = compact_json([&](JsonWriter& json) {
        json.begin_array();
        json.value(third);
        json.value(0.5);
        json.value(-2.0);
        json.value(1e300);
        json.value(5e-324);
        json.value(std::numeric_limits<double>::quiet_NaN());
        json.value(std::numeric_limits<double>::infinity());
        json.end_array();
    });
    const auto parsed = pmc::test::parse_json(text);
    ASSERT_TRUE(parsed.value) << parsed.error << " in " << text;
    const auto& array = parsed.value->as_array();
    ASSERT_EQ(array.size(), 7u);
    EXPECT_EQ(array[0].as_double(), third);
    EXPECT_EQ(array[1].as_double(), 0.5);
    EXPECT_EQ(array[2].as_double(), -2.0);
    EXPECT_EQ(array[3].as_double(), 1e300);
    EXPECT_EQ(array[4].as_double(), 5e-324);
    EXPECT_TRUE(array[5].is_null());
    EXPECT_TRUE(array[6].is_null());
}

TEST(JsonWriter, IndentedOutputIsValidJsonWithTheSameContent) {
    std::ostringstream out;
    JsonWriter json(out);
    json.begin_object();
    json.field("text", "line\nbreak \xe2\x82\xac");
    json.key("lods");
    json.begin_array();
    for (int k = 0; k < 3; ++k) {
        json.begin_object();
        json.field("index", k);
        json.end_object();
    }
    json.end_array();
    json.end_object();
    const auto parsed = pmc::test::parse_json(out.str());
    ASSERT_TRUE(parsed.value) << parsed.error << " in " << out.str();
    EXPECT_EQ((*parsed.value)["text"].as_string(), "line\nbreak \xe2\x82\xac");
    ASSERT_EQ((*parsed.value)["lods"].as_array().size(), 3u);
    EXPECT_EQ((*parsed.value)["lods"][2]["index"].as_uint(), 2u);
    EXPECT_NE(out.str().find("\n  \"lods\": [\n"), std::string::npos) << out.str();
}

TEST(JsonWriter, TopLevelScalars) {
    EXPECT_EQ(compact_json([](JsonWriter& json) { json.value("x"); }), R"("x")");
    EXPECT_EQ(compact_json([](JsonWriter& json) { json.value(7); }), "7");
}

TEST(JsonReader, RejectsInvalidJson) {
    for (const char* text : {"", "{", "[1,]", "{\"a\":1,}", "{'a':1}", "01", "1.", "-", "\"\x01\"",
                             "[1] 2", "nul", "\"\\x\"", "{\"a\" 1}", "\"\\ud800\""}) {
        EXPECT_FALSE(pmc::test::parse_json(text).value) << text;
    }
}

}  // namespace
}  // namespace pmc::cli
