#pragma once
// Where a PLY body's values come from: ASCII text or binary bytes of either endianness. Both
// sources offer the same small interface, so the element logic in ply_reader.cpp (vertices,
// faces, triangle strips, skipped elements) is written once, as a template over the source.
//
// A source reports errors in its own terms: the ASCII one by line, the binary one by the
// element's record index (binary bodies have no lines).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "ply_header.hpp"
#include "pmc/codec/status.hpp"
#include "reader_error.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

// Which record is being read, for messages: "vertex 12", "face 7".
struct RecordRef {
    const PlyElement* element;
    std::uint64_t index;

    std::string describe() const { return element->name + " " + std::to_string(index); }
};

class AsciiPlySource {
  public:
    AsciiPlySource(std::string_view body, std::uint64_t first_line, const std::string& name)
        : m_scanner(body, '\0', first_line), m_name(name) {}

    Status begin_record(const RecordRef& record);
    Status end_record(const RecordRef& record);
    Status end_body();

    // The value of a scalar (or list item) of type `type`. Integers are range-checked against
    // their declared type; reals must be numbers (out-of-range reals are reported, since
    // callers that keep a real need it finite).
    Status read_real(const RecordRef& record, PlyType type, std::string_view what, double& value);
    Status read_integer(const RecordRef& record, PlyType type, std::string_view what,
                        std::int64_t& value);
    // Checks that the value is a number of the type, without keeping it.
    Status skip_value(const RecordRef& record, PlyType type);
    // Skips `count` items of a list. (ASCII reads them one by one: count is bounded by the
    // values actually on the line, so a huge declared count just runs into the line's end.)
    Status skip_items(const RecordRef& record, PlyType type, std::uint64_t count);

    Error error(ErrorCode code, const RecordRef& record, std::string_view problem) const {
        return line_error(code, m_name, m_scanner.line(),
                          record.describe() + ": " + std::string(problem));
    }

  private:
    TextScanner m_scanner;
    const std::string& m_name;
};

class BinaryPlySource {
  public:
    BinaryPlySource(std::string_view body, bool big_endian, const std::string& name)
        : m_pos(reinterpret_cast<const unsigned char*>(body.data())),
          m_end(m_pos + body.size()),
          m_swap(big_endian != (std::endian::native == std::endian::big)),
          m_name(name) {}

    Status begin_record(const RecordRef&) { return {}; }
    Status end_record(const RecordRef&) { return {}; }
    Status end_body();

    Status read_real(const RecordRef& record, PlyType type, std::string_view what, double& value) {
        PMC_TRY(require(record, ply_type_size(type), what));
        value = load_real(type);
        return {};
    }
    Status read_integer(const RecordRef& record, PlyType type, std::string_view what,
                        std::int64_t& value) {
        PMC_TRY(require(record, ply_type_size(type), what));
        value = load_integer(type);
        return {};
    }
    Status skip_value(const RecordRef& record, PlyType type) {
        PMC_TRY(require(record, ply_type_size(type), "a value"));
        m_pos += ply_type_size(type);
        return {};
    }
    Status skip_items(const RecordRef& record, PlyType type, std::uint64_t count);
    // Skips `count` records of `record_bytes` each in one step (elements without lists).
    Status skip_records(const RecordRef& record, std::uint64_t count, std::size_t record_bytes);
    // Ensures `count` values of `type` are available, so a list can then be read unchecked.
    Status require_items(const RecordRef& record, PlyType type, std::uint64_t count,
                         std::string_view what);

    // Unchecked loads: callers have called require() or require_items() first.
    double load_real(PlyType type);
    std::int64_t load_integer(PlyType type);

    Error error(ErrorCode code, const RecordRef& record, std::string_view problem) const {
        return record_error(code, m_name, record.element->name, record.index, problem);
    }

  private:
    Status require(const RecordRef& record, std::size_t bytes, std::string_view what) {
        if (static_cast<std::size_t>(m_end - m_pos) < bytes)
            return truncated(record, what);
        return {};
    }
    Error truncated(const RecordRef& record, std::string_view what) const;

    template <typename T>
    T load() {
        T value;
        std::memcpy(&value, m_pos, sizeof(T));
        m_pos += sizeof(T);
        if constexpr (sizeof(T) > 1) {
            if (m_swap)
                value = byte_swapped(value);
        }
        return value;
    }

    template <typename T>
    static T byte_swapped(T value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
            const unsigned char t = bytes[i];
            bytes[i] = bytes[sizeof(T) - 1 - i];
            bytes[sizeof(T) - 1 - i] = t;
        }
        std::memcpy(&value, bytes, sizeof(T));
        return value;
    }

    const unsigned char* m_pos;
    const unsigned char* m_end;
    bool m_swap;
    const std::string& m_name;
};

}  // namespace pmc::io::detail
