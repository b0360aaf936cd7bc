#pragma once
// The one way the readers word what a file holds that pmc does not keep (mesh_file.hpp's
// NotKept): each reader counts as it parses and the tally turns the counts into items such as
//   "OBJ texture coordinates (vt, 1,234 lines)"   what, detail, count and unit
//   "PLY vertex property red (uchar)"             what and detail, no count
// Items appear in the order first noted; noting the same what and detail again adds to the
// count, so a reader may note once per record or once per element, as is cheaper.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/io/mesh_file.hpp"

namespace pmc::io::detail {

// What the count counts (singular and plural come from the unit), or none for no count.
enum class CountUnit { none, lines, vertices, faces, records, corners };

class NotKeptTally {
  public:
    // Adds `count` to the item (`what`, `detail`); a count of 0 with a unit notes nothing.
    void note(std::string_view what, std::string_view detail, std::uint64_t count, CountUnit unit);
    NotKept items() const;

  private:
    struct Item {
        std::string what;
        std::string detail;
        std::uint64_t count = 0;
        CountUnit unit = CountUnit::none;
    };
    std::vector<Item> m_items;
};

// 1234567 -> "1,234,567", as the items write counts.
std::string grouped_count(std::uint64_t value);

}  // namespace pmc::io::detail
