#pragma once
// Close matches for model names the user mistyped: the suggestions pmc-get and pmc show give
// for unknown and ambiguous names.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pmc::storage {

// Levenshtein distance (insertions, deletions, substitutions), on bytes.
std::size_t edit_distance(std::string_view a, std::string_view b);

// Names that plausibly meant `query`, best first, at most `limit`: names containing the query
// (ending with it first), then names whose full text or last path component is within a
// third of the query's length in edits (at least 2). Ties by name.
std::vector<std::string> nearest_names(std::string_view query,
                                       const std::vector<std::string>& names, std::size_t limit);

// "a, b, c" (and "... (N more)" beyond `limit`).
std::string join_names(const std::vector<std::string>& names, std::size_t limit);

}  // namespace pmc::storage
