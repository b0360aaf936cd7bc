#include "not_kept_tally.hpp"

namespace pmc::io::detail {

namespace {

std::string_view unit_word(CountUnit unit, std::uint64_t count) {
    const bool one = count == 1;
    switch (unit) {
        case CountUnit::none:
            return {};
        case CountUnit::lines:
            return one ? "line" : "lines";
        case CountUnit::vertices:
            return one ? "vertex" : "vertices";
        case CountUnit::faces:
            return one ? "face" : "faces";
        case CountUnit::records:
            return one ? "record" : "records";
        case CountUnit::corners:
            return one ? "corner" : "corners";
    }
    return {};
}

}  // namespace

void NotKeptTally::note(std::string_view what, std::string_view detail, std::uint64_t count,
                        CountUnit unit) {
    if (unit != CountUnit::none && count == 0)
        return;
    for (Item& item : m_items) {
        if (item.what == what && item.detail == detail && item.unit == unit) {
            item.count += count;
            return;
        }
    }
    m_items.push_back(Item{std::string(what), std::string(detail), count, unit});
}

NotKept NotKeptTally::items() const {
    NotKept items;
    items.reserve(m_items.size());
    for (const Item& item : m_items) {
        std::string text = item.what;
        std::string inside = item.detail;
        if (item.unit != CountUnit::none) {
            if (!inside.empty())
                inside += ", ";
            inside.append(grouped_count(item.count))
                .append(" ")
                .append(unit_word(item.unit, item.count));
        }
        if (!inside.empty())
            text.append(" (").append(inside).append(")");
        items.push_back(std::move(text));
    }
    return items;
}

std::string grouped_count(std::uint64_t value) {
    std::string digits = std::to_string(value);
    std::string grouped;
    grouped.reserve(digits.size() + digits.size() / 3);
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i != 0 && (digits.size() - i) % 3 == 0)
            grouped += ',';
        grouped += digits[i];
    }
    return grouped;
}

}  // namespace pmc::io::detail
