#include "name_match.hpp"

#include <algorithm>
#include <tuple>

namespace pmc::storage {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        row[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::vector<std::string> nearest_names(std::string_view query,
                                       const std::vector<std::string>& names, std::size_t limit) {
    const std::size_t allowed = std::max<std::size_t>(2, query.size() / 3);
    // (rank, distance, name): rank 0 ends with the query, 1 contains it, 2 is a few edits off.
    std::vector<std::tuple<int, std::size_t, std::string>> scored;
    for (const std::string& name : names) {
        const std::string_view last = std::string_view(name).substr(name.rfind('/') + 1);
        const std::size_t distance =
            std::min(edit_distance(query, name), edit_distance(query, last));
        if (!query.empty() && name.ends_with(query)) {
            scored.emplace_back(0, distance, name);
        } else if (!query.empty() && name.find(query) != std::string::npos) {
            scored.emplace_back(1, distance, name);
        } else if (distance <= allowed) {
            scored.emplace_back(2, distance, name);
        }
    }
    std::sort(scored.begin(), scored.end());
    std::vector<std::string> best;
    for (std::size_t i = 0; i < scored.size() && i < limit; ++i) {
        best.push_back(std::get<2>(scored[i]));
    }
    return best;
}

std::string join_names(const std::vector<std::string>& names, std::size_t limit) {
    std::string text;
    for (std::size_t i = 0; i < names.size() && i < limit; ++i) {
        text += (i == 0 ? "" : ", ") + names[i];
    }
    if (names.size() > limit) {
        text += ", ... (" + std::to_string(names.size() - limit) + " more)";
    }
    return text;
}

}  // namespace pmc::storage
