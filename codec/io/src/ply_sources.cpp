#include "ply_sources.hpp"

#include <cassert>
#include <limits>

#include "scan_errors.hpp"

namespace pmc::io::detail {

namespace {

struct IntegerRange {
    std::int64_t min;
    std::int64_t max;
};

IntegerRange integer_range(PlyType type) {
    switch (type) {
        case PlyType::int8:
            return {-128, 127};
        case PlyType::uint8:
            return {0, 255};
        case PlyType::int16:
            return {-32768, 32767};
        case PlyType::uint16:
            return {0, 65535};
        case PlyType::int32:
            return {std::numeric_limits<std::int32_t>::min(),
                    std::numeric_limits<std::int32_t>::max()};
        case PlyType::uint32:
            return {0, std::numeric_limits<std::uint32_t>::max()};
        case PlyType::float32:
        case PlyType::float64:
            break;
    }
    return {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()};
}

}  // namespace

// --- ASCII ------------------------------------------------------------------------------------

Status AsciiPlySource::begin_record(const RecordRef& record) {
    if (!m_scanner.skip_empty_lines()) {
        return line_error(ErrorCode::parse_error, m_name, m_scanner.line(),
                          "file ends after " + std::to_string(record.index) + " of the " +
                              std::to_string(record.element->count) + " '" + record.element->name +
                              "' records the header declares");
    }
    return {};
}

Status AsciiPlySource::end_record(const RecordRef& record) {
    if (!m_scanner.at_line_end()) {
        return error(
            ErrorCode::parse_error, record,
            "unexpected " + m_scanner.quote_token() + " after the values the header declares");
    }
    m_scanner.next_line();
    return {};
}

Status AsciiPlySource::end_body() {
    if (m_scanner.skip_empty_lines()) {
        return line_error(ErrorCode::parse_error, m_name, m_scanner.line(),
                          "unexpected " + m_scanner.quote_token() +
                              " after the last element (more records than the header declares?)");
    }
    return {};
}

Status AsciiPlySource::read_real(const RecordRef& record, PlyType type, std::string_view what,
                                 double& value) {
    if (ply_type_is_integer(type)) {
        std::int64_t integer = 0;
        PMC_TRY(read_integer(record, type, what, integer));
        value = static_cast<double>(integer);
        return {};
    }
    const Scan result = m_scanner.read_double(value);
    if (result != Scan::ok)
        return scan_error(result, m_scanner, m_name, record.describe(), what);
    return {};
}

Status AsciiPlySource::read_integer(const RecordRef& record, PlyType type, std::string_view what,
                                    std::int64_t& value) {
    const Scan result = m_scanner.read_integer(value);
    if (result != Scan::ok) {
        return scan_error(result, m_scanner, m_name, record.describe(),
                          std::string(what) + " (" + ply_type_name(type) + ")",
                          ErrorCode::parse_error);
    }
    const IntegerRange range = integer_range(type);
    if (value < range.min || value > range.max) {
        return error(ErrorCode::parse_error, record,
                     std::string(what) + " " + std::to_string(value) + " does not fit type " +
                         ply_type_name(type));
    }
    return {};
}

Status AsciiPlySource::skip_value(const RecordRef& record, PlyType type) {
    if (ply_type_is_integer(type)) {
        std::int64_t ignored = 0;
        return read_integer(record, type, "a value", ignored);
    }
    double ignored = 0.0;
    const Scan result = m_scanner.read_double(ignored);
    if (result == Scan::out_of_range) {
        m_scanner.read_token();  // a value nobody keeps may be as large as it likes
        return {};
    }
    if (result != Scan::ok) {
        return scan_error(result, m_scanner, m_name, record.describe(), "a value");
    }
    return {};
}

Status AsciiPlySource::skip_items(const RecordRef& record, PlyType type, std::uint64_t count) {
    for (std::uint64_t i = 0; i < count; ++i)
        PMC_TRY(skip_value(record, type));
    return {};
}

// --- binary -----------------------------------------------------------------------------------

Status BinaryPlySource::end_body() {
    if (m_pos != m_end) {
        return make_error(ErrorCode::parse_error,
                          (m_name.empty() ? std::string() : m_name + ": ") +
                              std::to_string(m_end - m_pos) +
                              " bytes follow the last element (more records than the header "
                              "declares?)");
    }
    return {};
}

Error BinaryPlySource::truncated(const RecordRef& record, std::string_view what) const {
    return error(ErrorCode::parse_error, record,
                 "body ends inside the record (reading " + std::string(what) +
                     "): truncated file or wrong header counts");
}

Status BinaryPlySource::require_items(const RecordRef& record, PlyType type, std::uint64_t count,
                                      std::string_view what) {
    const std::size_t left = static_cast<std::size_t>(m_end - m_pos);
    if (count > left / ply_type_size(type))
        return truncated(record, what);
    return {};
}

Status BinaryPlySource::skip_items(const RecordRef& record, PlyType type, std::uint64_t count) {
    PMC_TRY(require_items(record, type, count, "a list"));
    m_pos += count * ply_type_size(type);
    return {};
}

Status BinaryPlySource::skip_records(const RecordRef& record, std::uint64_t count,
                                     std::size_t record_bytes) {
    const std::size_t left = static_cast<std::size_t>(m_end - m_pos);
    if (record_bytes != 0 && count > left / record_bytes) {
        return truncated(record, "the element's records");
    }
    m_pos += count * record_bytes;
    return {};
}

double BinaryPlySource::load_real(PlyType type) {
    switch (type) {
        case PlyType::float32:
            return static_cast<double>(load<float>());
        case PlyType::float64:
            return load<double>();
        default:
            return static_cast<double>(load_integer(type));
    }
}

std::int64_t BinaryPlySource::load_integer(PlyType type) {
    switch (type) {
        case PlyType::int8:
            return load<std::int8_t>();
        case PlyType::uint8:
            return load<std::uint8_t>();
        case PlyType::int16:
            return load<std::int16_t>();
        case PlyType::uint16:
            return load<std::uint16_t>();
        case PlyType::int32:
            return load<std::int32_t>();
        case PlyType::uint32:
            return load<std::uint32_t>();
        // Reals are never read as integers: the header parser only allows integer list
        // counts, and the element readers check index types before reading. (Converting a
        // hostile NaN would be undefined behaviour, so the bytes are skipped, not converted.)
        case PlyType::float32:
        case PlyType::float64:
            assert(false && "real PLY value read as an integer");
            m_pos += ply_type_size(type);
            return 0;
    }
    return 0;
}

}  // namespace pmc::io::detail
