#include "byte_ranges.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <optional>

namespace pmc::cli::serve {

namespace {

// A range-spec as written: int-range "first-[last]" or suffix-range "-length".
struct RangeSpec {
    bool suffix = false;
    std::uint64_t first = 0;
    std::optional<std::uint64_t> last;  // int-range only; nullopt = to the end
    std::uint64_t suffix_length = 0;
};

bool is_ows(char c) {
    return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view text) {
    while (!text.empty() && is_ows(text.front())) {
        text.remove_prefix(1);
    }
    while (!text.empty() && is_ows(text.back())) {
        text.remove_suffix(1);
    }
    return text;
}

// 1*DIGIT; values past 2^64 - 1 saturate (they only ever mean "beyond the end").
std::optional<std::uint64_t> parse_digits(std::string_view text) {
    if (text.empty()) {
        return std::nullopt;
    }
    std::uint64_t value = 0;
    constexpr std::uint64_t k_max = std::numeric_limits<std::uint64_t>::max();
    for (char c : text) {
        if (c < '0' || c > '9') {
            return std::nullopt;
        }
        const auto digit = static_cast<std::uint64_t>(c - '0');
        value = value > (k_max - digit) / 10 ? k_max : value * 10 + digit;
    }
    return value;
}

// One range-spec; nullopt when it does not parse (or is an int-range with last < first, which
// RFC 9110 section 14.1.1 calls invalid).
std::optional<RangeSpec> parse_spec(std::string_view text) {
    const std::size_t dash = text.find('-');
    if (dash == std::string_view::npos) {
        return std::nullopt;
    }
    RangeSpec spec;
    const std::string_view before = text.substr(0, dash);
    const std::string_view after = text.substr(dash + 1);
    if (before.empty()) {
        const auto length = parse_digits(after);
        if (!length) {
            return std::nullopt;
        }
        spec.suffix = true;
        spec.suffix_length = *length;
        return spec;
    }
    const auto first = parse_digits(before);
    if (!first) {
        return std::nullopt;
    }
    spec.first = *first;
    if (!after.empty()) {
        spec.last = parse_digits(after);
        if (!spec.last || *spec.last < spec.first) {
            return std::nullopt;
        }
    }
    return spec;
}

// The bytes a spec selects of a representation of `length` bytes; nullopt when unsatisfiable.
std::optional<ByteRange> resolve(const RangeSpec& spec, std::uint64_t length) {
    if (length == 0) {
        return std::nullopt;
    }
    if (spec.suffix) {
        if (spec.suffix_length == 0) {
            return std::nullopt;
        }
        return ByteRange{length - std::min(spec.suffix_length, length), length - 1};
    }
    if (spec.first >= length) {
        return std::nullopt;
    }
    return ByteRange{spec.first, std::min(spec.last.value_or(length - 1), length - 1)};
}

bool starts_with_bytes_unit(std::string_view header) {
    constexpr std::string_view k_unit = "bytes=";
    if (header.size() < k_unit.size()) {
        return false;
    }
    for (std::size_t i = 0; i < k_unit.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(header[i])) != k_unit[i]) {
            return false;
        }
    }
    return true;
}

// The range-set's specs, or nullopt when any element fails to parse. Empty list elements
// (", ,") are skipped, as RFC 9110 section 5.6.1 asks of a recipient.
std::optional<std::vector<RangeSpec>> parse_specs(std::string_view set) {
    std::vector<RangeSpec> specs;
    while (true) {
        const std::size_t comma = set.find(',');
        const std::string_view element = trim(set.substr(0, comma));
        if (!element.empty()) {
            const auto spec = parse_spec(element);
            if (!spec || specs.size() == k_max_byte_ranges) {
                return std::nullopt;
            }
            specs.push_back(*spec);
        }
        if (comma == std::string_view::npos) {
            break;
        }
        set.remove_prefix(comma + 1);
    }
    if (specs.empty()) {
        return std::nullopt;
    }
    return specs;
}

std::vector<ByteRange> merge(std::vector<ByteRange> ranges) {
    std::sort(ranges.begin(), ranges.end(),
              [](const ByteRange& a, const ByteRange& b) { return a.first < b.first; });
    std::vector<ByteRange> merged;
    for (const ByteRange& range : ranges) {
        if (!merged.empty() && range.first <= merged.back().last + 1) {
            merged.back().last = std::max(merged.back().last, range.last);
        } else {
            merged.push_back(range);
        }
    }
    return merged;
}

}  // namespace

RangeRequest parse_range_header(std::string_view header, std::uint64_t length) {
    header = trim(header);
    if (!starts_with_bytes_unit(header)) {
        return {};
    }
    const auto specs = parse_specs(header.substr(6));
    if (!specs) {
        return {};
    }
    std::vector<ByteRange> ranges;
    for (const RangeSpec& spec : *specs) {
        if (const auto range = resolve(spec, length)) {
            ranges.push_back(*range);
        }
    }
    if (ranges.empty()) {
        return {RangeOutcome::unsatisfiable, {}};
    }
    return {RangeOutcome::satisfiable, merge(std::move(ranges))};
}

}  // namespace pmc::cli::serve
