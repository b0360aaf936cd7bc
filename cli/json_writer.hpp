#pragma once
// A tiny streaming JSON writer for `--json` output: values go straight to the stream, commas and
// indentation are inserted as needed. Misuse (a value where a key is due, unbalanced ends) is a
// caller mistake and asserts. Strings are escaped per RFC 8259; bytes that are not valid UTF-8
// are written as U+FFFD so that the output is always valid JSON. Doubles are written in the
// shortest form that reads back to the same value; NaN and infinities (which JSON lacks) as
// null.

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace pmc::cli {

enum class JsonStyle { compact, indented };

class JsonWriter {
  public:
    explicit JsonWriter(std::ostream& out, JsonStyle style = JsonStyle::indented);

    void begin_object();
    void end_object();
    void begin_array();
    void end_array();

    // Inside an object: the key of the next value.
    void key(std::string_view name);

    void value(std::string_view text);
    void value(const char* text) { value(std::string_view(text)); }
    void value(const std::string& text) { value(std::string_view(text)); }
    void value(bool flag);
    void value(double number);
    void value(std::int64_t number);
    void value(std::uint64_t number);
    void value(int number) { value(static_cast<std::int64_t>(number)); }
    void value(unsigned number) { value(static_cast<std::uint64_t>(number)); }
    void null();

    // key(name) then value(v).
    template <typename T>
    void field(std::string_view name, const T& v) {
        key(name);
        value(v);
    }

    // True once the top-level value is complete.
    bool done() const { return m_stack.empty() && m_wrote_top_level; }

  private:
    enum class Scope { object, array };
    struct Level {
        Scope scope;
        bool empty = true;
    };

    void before_value();
    void begin(Scope scope, char bracket);
    void end(Scope scope, char bracket);
    void newline();
    void write_string(std::string_view text);

    std::ostream& m_out;
    JsonStyle m_style;
    std::vector<Level> m_stack;
    bool m_key_pending = false;
    bool m_wrote_top_level = false;
};

// `text` as a JSON string literal, quotes included.
std::string json_quote(std::string_view text);

}  // namespace pmc::cli
