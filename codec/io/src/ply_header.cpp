#include "ply_header.hpp"

#include <array>
#include <charconv>

#include "reader_error.hpp"

namespace pmc::io::detail {

namespace {

struct TypeName {
    std::string_view name;
    PlyType type;
};

constexpr std::array<TypeName, 16> k_type_names = {{
    {"char", PlyType::int8},
    {"int8", PlyType::int8},
    {"uchar", PlyType::uint8},
    {"uint8", PlyType::uint8},
    {"short", PlyType::int16},
    {"int16", PlyType::int16},
    {"ushort", PlyType::uint16},
    {"uint16", PlyType::uint16},
    {"int", PlyType::int32},
    {"int32", PlyType::int32},
    {"uint", PlyType::uint32},
    {"uint32", PlyType::uint32},
    {"float", PlyType::float32},
    {"float32", PlyType::float32},
    {"double", PlyType::float64},
    {"float64", PlyType::float64},
}};

std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
            ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t')
            ++i;
        if (i > start)
            words.push_back(line.substr(start, i - start));
    }
    return words;
}

// How the header's lines end. Fixed by the first line ("ply"): a binary body may begin with a
// 0x0A byte, so a header whose lines end with a lone CR must not take the byte after its
// end_header's CR as part of that line end.
enum class LineEnd { lf, crlf, cr };

std::optional<LineEnd> line_end_after_magic(std::string_view bytes) {
    if (bytes.substr(0, 3) != "ply")
        return std::nullopt;
    std::size_t i = 3;
    while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t'))
        ++i;  // trailing blanks, as some writers leave them
    const std::string_view end = bytes.substr(i, 2);
    if (end.starts_with("\r\n"))
        return LineEnd::crlf;
    if (end.starts_with("\r"))
        return LineEnd::cr;
    if (end.starts_with("\n"))
        return LineEnd::lf;
    return std::nullopt;
}

// Reads one header line starting at `offset`; returns the line without its line end and moves
// `offset` past it. nullopt at the end of the bytes (a header must end with a line end). A line
// ending in "\r\n" in an LF header reads as the line without its CR (trailing blank).
std::optional<std::string_view> next_header_line(std::string_view bytes, LineEnd style,
                                                 std::size_t& offset) {
    const char terminator = style == LineEnd::cr ? '\r' : '\n';
    const std::size_t end = bytes.find(terminator, offset);
    if (end == std::string_view::npos)
        return std::nullopt;
    std::string_view line = bytes.substr(offset, end - offset);
    if (style != LineEnd::cr && !line.empty() && line.back() == '\r')
        line.remove_suffix(1);
    offset = end + 1;
    return line;
}

class HeaderParser {
  public:
    // `file_size`: of the whole file, of which `bytes` may be only the head.
    HeaderParser(std::string_view bytes, const std::string& name, std::uint64_t file_size)
        : m_bytes(bytes), m_name(name), m_file_size(file_size) {}

    Result<PlyHeader> parse();
    // Whether parse() failed because `bytes` ended before "end_header".
    bool ran_out() const { return m_ran_out; }

  private:
    Status parse_line(std::string_view line, const std::vector<std::string_view>& words);
    Status parse_format(const std::vector<std::string_view>& words);
    Status parse_element(const std::vector<std::string_view>& words);
    Status parse_property(const std::vector<std::string_view>& words);
    Result<PlyType> type_of(std::string_view word) const;
    Status check_body_size() const;

    Error error(std::string_view problem) const {
        return line_error(ErrorCode::parse_error, m_name, m_line, problem);
    }

    std::string_view m_bytes;
    const std::string& m_name;
    std::uint64_t m_file_size;
    bool m_ran_out = false;
    PlyHeader m_header;
    std::uint64_t m_line = 0;
    bool m_has_format = false;
    bool m_done = false;
};

Result<PlyHeader> HeaderParser::parse() {
    m_line = 1;
    const std::optional<LineEnd> style = line_end_after_magic(m_bytes);
    if (!style) {
        // A head cut inside the first line proves nothing yet (check_ply_head).
        const std::string_view magic = "ply";
        m_ran_out =
            m_bytes.size() < magic.size()
                ? magic.starts_with(m_bytes)
                : m_bytes.starts_with(magic) &&
                      m_bytes.find_first_not_of(" \t", magic.size()) == std::string_view::npos;
        return error("not a PLY file (the first line must be \"ply\")");
    }
    std::size_t offset = 0;
    next_header_line(m_bytes, *style, offset);
    while (!m_done) {
        const auto line = next_header_line(m_bytes, *style, offset);
        ++m_line;
        if (!line) {
            m_ran_out = true;
            return error("the header has no \"end_header\" line");
        }
        PMC_TRY(parse_line(*line, split_words(*line)));
    }
    if (!m_has_format)
        return error("the header has no \"format\" line");
    m_header.body_offset = offset;
    m_header.body_first_line = m_line + 1;
    PMC_TRY(check_body_size());
    return std::move(m_header);
}

// The text of a comment or obj_info line: after the keyword and one blank, as it is.
std::string_view text_after_keyword(std::string_view line, std::string_view keyword) {
    std::string_view text = line.substr(line.find(keyword) + keyword.size());
    if (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
        text.remove_prefix(1);
    return text;
}

Status HeaderParser::parse_line(std::string_view line, const std::vector<std::string_view>& words) {
    if (words.empty())
        return {};  // tolerated: some writers leave blank header lines
    const std::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") {
        m_header.comments.push_back(
            MetadataLine{std::string(keyword), std::string(text_after_keyword(line, keyword))});
        return {};
    }
    if (keyword == "format")
        return parse_format(words);
    if (keyword == "element")
        return parse_element(words);
    if (keyword == "property")
        return parse_property(words);
    if (keyword == "end_header") {
        if (words.size() != 1)
            return error("unexpected words after \"end_header\"");
        m_done = true;
        return {};
    }
    return error("unknown header keyword '" + std::string(keyword.substr(0, 32)) + "'");
}

Status HeaderParser::parse_format(const std::vector<std::string_view>& words) {
    if (m_has_format)
        return error("a second \"format\" line");
    if (words.size() != 3)
        return error("expected \"format <encoding> 1.0\"");
    if (words[1] == "ascii") {
        m_header.encoding = PlyEncoding::ascii;
    } else if (words[1] == "binary_little_endian") {
        m_header.encoding = PlyEncoding::binary_little_endian;
    } else if (words[1] == "binary_big_endian") {
        m_header.encoding = PlyEncoding::binary_big_endian;
    } else {
        return error("unknown encoding '" + std::string(words[1].substr(0, 32)) + "'");
    }
    if (words[2] != "1.0" && words[2] != "1") {
        return error("unsupported PLY version '" + std::string(words[2].substr(0, 32)) + "'");
    }
    m_has_format = true;
    return {};
}

Status HeaderParser::parse_element(const std::vector<std::string_view>& words) {
    if (words.size() != 3)
        return error("expected \"element <name> <count>\"");
    PlyElement element;
    element.name = std::string(words[1]);
    element.header_line = m_line;
    const std::string_view count = words[2];
    const auto [ptr, ec] =
        std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (ec != std::errc() || ptr != count.data() + count.size()) {
        return error("element '" + element.name + "' has a bad count '" +
                     std::string(count.substr(0, 32)) + "'");
    }
    if (m_header.find(element.name) != nullptr) {
        return error("element '" + element.name + "' is declared twice");
    }
    m_header.elements.push_back(std::move(element));
    return {};
}

Result<PlyType> HeaderParser::type_of(std::string_view word) const {
    const auto type = ply_type_from_name(word);
    if (!type)
        return error("unknown property type '" + std::string(word.substr(0, 32)) + "'");
    return *type;
}

Status HeaderParser::parse_property(const std::vector<std::string_view>& words) {
    if (m_header.elements.empty())
        return error("a property before any element");
    PlyProperty property;
    if (words.size() == 5 && words[1] == "list") {
        property.is_list = true;
        PMC_TRY_ASSIGN(property.count_type, type_of(words[2]));
        PMC_TRY_ASSIGN(property.type, type_of(words[3]));
        if (!ply_type_is_integer(property.count_type)) {
            return error("a list count must have an integer type");
        }
        property.name = std::string(words[4]);
    } else if (words.size() == 3 && words[1] != "list") {
        PMC_TRY_ASSIGN(property.type, type_of(words[1]));
        property.name = std::string(words[2]);
    } else {
        return error(
            "expected \"property <type> <name>\" or "
            "\"property list <count type> <item type> <name>\"");
    }
    PlyElement& element = m_header.elements.back();
    if (element.find(property.name) >= 0) {
        return error("property '" + property.name + "' of element '" + element.name +
                     "' is declared twice");
    }
    element.properties.push_back(std::move(property));
    return {};
}

Status HeaderParser::check_body_size() const {
    const std::uint64_t body = m_file_size - m_header.body_offset;
    // An ASCII body may omit its final newline.
    std::uint64_t available = body + (m_header.encoding == PlyEncoding::ascii ? 1 : 0);
    for (const PlyElement& element : m_header.elements) {
        if (element.count == 0)
            continue;
        const std::size_t min_bytes = element.min_record_bytes(m_header.encoding);
        if (m_header.encoding == PlyEncoding::ascii && element.properties.empty()) {
            return line_error(ErrorCode::parse_error, m_name, element.header_line,
                              "element '" + element.name + "' has records but no properties");
        }
        if (min_bytes == 0)
            continue;
        if (element.count > available / min_bytes) {
            return line_error(ErrorCode::parse_error, m_name, element.header_line,
                              "header declares " + std::to_string(element.count) + " '" +
                                  element.name + "' records of at least " +
                                  std::to_string(min_bytes) + " bytes, but the body has " +
                                  std::to_string(body) +
                                  " bytes in all (truncated file or wrong counts)");
        }
        available -= element.count * min_bytes;
    }
    return {};
}

}  // namespace

Status check_ply_head(std::string_view head, std::uint64_t file_size, const std::string& name) {
    HeaderParser parser(head, name, file_size);
    const Result<PlyHeader> header = parser.parse();
    if (header.ok() || (parser.ran_out() && head.size() < file_size))
        return {};  // fits, or the header goes on past the head: the full parse decides
    return header.error();
}

Result<PlyHeader> parse_ply_header(std::string_view bytes, const std::string& name) {
    HeaderParser parser(bytes, name, bytes.size());
    return parser.parse();
}

std::size_t ply_type_size(PlyType type) {
    switch (type) {
        case PlyType::int8:
        case PlyType::uint8:
            return 1;
        case PlyType::int16:
        case PlyType::uint16:
            return 2;
        case PlyType::int32:
        case PlyType::uint32:
        case PlyType::float32:
            return 4;
        case PlyType::float64:
            return 8;
    }
    return 0;
}

bool ply_type_is_integer(PlyType type) {
    return type != PlyType::float32 && type != PlyType::float64;
}

std::optional<PlyType> ply_type_from_name(std::string_view name) {
    for (const TypeName& entry : k_type_names) {
        if (entry.name == name)
            return entry.type;
    }
    return std::nullopt;
}

const char* ply_type_name(PlyType type) {
    switch (type) {
        case PlyType::int8:
            return "char";
        case PlyType::uint8:
            return "uchar";
        case PlyType::int16:
            return "short";
        case PlyType::uint16:
            return "ushort";
        case PlyType::int32:
            return "int";
        case PlyType::uint32:
            return "uint";
        case PlyType::float32:
            return "float";
        case PlyType::float64:
            return "double";
    }
    return "?";
}

ScalarType scalar_type_of(PlyType type) {
    switch (type) {
        case PlyType::int8:
            return ScalarType::i8;
        case PlyType::uint8:
            return ScalarType::u8;
        case PlyType::int16:
            return ScalarType::i16;
        case PlyType::uint16:
            return ScalarType::u16;
        case PlyType::int32:
            return ScalarType::i32;
        case PlyType::uint32:
            return ScalarType::u32;
        case PlyType::float32:
            return ScalarType::f32;
        case PlyType::float64:
            return ScalarType::f64;
    }
    return ScalarType::f64;
}

PlyType ply_type_of(ScalarType type) {
    switch (type) {
        case ScalarType::i8:
            return PlyType::int8;
        case ScalarType::u8:
            return PlyType::uint8;
        case ScalarType::i16:
            return PlyType::int16;
        case ScalarType::u16:
            return PlyType::uint16;
        case ScalarType::i32:
            return PlyType::int32;
        case ScalarType::u32:
            return PlyType::uint32;
        case ScalarType::f32:
            return PlyType::float32;
        case ScalarType::f64:
            return PlyType::float64;
    }
    return PlyType::float64;
}

int PlyElement::find(std::string_view property_name) const {
    for (std::size_t i = 0; i < properties.size(); ++i) {
        if (properties[i].name == property_name)
            return static_cast<int>(i);
    }
    return -1;
}

std::size_t PlyElement::min_record_bytes(PlyEncoding encoding) const {
    std::size_t bytes = 0;
    for (const PlyProperty& property : properties) {
        if (encoding == PlyEncoding::ascii) {
            bytes += 2;
        } else {
            bytes += ply_type_size(property.is_list ? property.count_type : property.type);
        }
    }
    return bytes;
}

std::size_t PlyElement::fixed_record_bytes() const {
    std::size_t bytes = 0;
    for (const PlyProperty& property : properties) {
        if (property.is_list)
            return 0;
        bytes += ply_type_size(property.type);
    }
    return bytes;
}

const PlyElement* PlyHeader::find(std::string_view element_name) const {
    for (const PlyElement& element : elements) {
        if (element.name == element_name)
            return &element;
    }
    return nullptr;
}

}  // namespace pmc::io::detail
