#pragma once
// The Range request header (RFC 9110, section 14), for one representation of known length.
// Pure: no I/O. What the caller does with each outcome is RFC 9110 section 14.2's rule:
//   whole          ignore the header and answer 200 with the whole representation (no Range
//                  header, a unit other than "bytes", a header that does not parse, or more
//                  ranges than k_max_byte_ranges: the RFC lets a server ignore all of these);
//   satisfiable    answer 206 with `ranges` (one range: a Content-Range header; several:
//                  multipart/byteranges, one part per range in this order);
//   unsatisfiable  answer 416 with "Content-Range: bytes */<length>".
// Overlapping and adjacent ranges are merged and the result sorted (section 14.2 allows both),
// so no byte is sent twice and a request cannot make the answer longer than the representation
// plus the parts' headers.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace pmc::cli::serve {

// At most this many range-specs in one header; more is ignored (the whole representation).
inline constexpr std::size_t k_max_byte_ranges = 64;

struct ByteRange {
    std::uint64_t first = 0;  // inclusive
    std::uint64_t last = 0;   // inclusive, < the representation's length

    std::uint64_t size() const { return last - first + 1; }
    bool operator==(const ByteRange&) const = default;
};

enum class RangeOutcome { whole, satisfiable, unsatisfiable };

struct RangeRequest {
    RangeOutcome outcome = RangeOutcome::whole;
    std::vector<ByteRange> ranges;  // sorted, disjoint, non-adjacent; only when satisfiable
};

// `header` is the Range field value (without the name), `length` the representation's size.
RangeRequest parse_range_header(std::string_view header, std::uint64_t length);

}  // namespace pmc::cli::serve
