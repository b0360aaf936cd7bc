#include "bench_table.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

namespace pmc::cli {

namespace {

constexpr std::size_t k_gap = 2;  // spaces between columns

void pad(std::ostream& out, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
        out << ' ';
}

// Where column `column` starts in a printed line.
std::size_t column_start(const std::vector<std::size_t>& widths, std::size_t column) {
    std::size_t start = 0;
    for (std::size_t c = 0; c < column; ++c)
        start += widths[c] + k_gap;
    return start;
}

}  // namespace

TextTable::TextTable(std::vector<TableColumn> columns) : m_columns(std::move(columns)) {}

void TextTable::add_row(std::vector<std::string> cells) {
    assert(cells.size() == m_columns.size());
    m_rows.push_back({std::move(cells), {}});
}

void TextTable::add_note_row(std::vector<std::string> cells, std::string note) {
    assert(cells.size() <= m_columns.size());
    m_rows.push_back({std::move(cells), std::move(note)});
}

std::vector<std::size_t> TextTable::column_widths() const {
    std::vector<std::size_t> widths;
    for (const TableColumn& column : m_columns)
        widths.push_back(column.header.size());
    for (const Row& row : m_rows) {
        for (std::size_t c = 0; c < row.cells.size(); ++c)
            widths[c] = std::max(widths[c], row.cells[c].size());
    }
    // A group label wider than its columns widens the group's last column.
    for (std::size_t begin = 0; begin < m_columns.size();) {
        std::size_t end = begin + 1;
        while (end < m_columns.size() && m_columns[end].group == m_columns[begin].group)
            ++end;
        std::size_t span = (end - begin - 1) * k_gap;
        for (std::size_t c = begin; c < end; ++c)
            span += widths[c];
        if (m_columns[begin].group.size() > span)
            widths[end - 1] += m_columns[begin].group.size() - span;
        begin = end;
    }
    return widths;
}

void TextTable::print_groups(std::ostream& out, const std::vector<std::size_t>& widths) const {
    const bool any_group = std::any_of(m_columns.begin(), m_columns.end(),
                                       [](const TableColumn& c) { return !c.group.empty(); });
    if (!any_group)
        return;
    // Each label starts over its group's first column and runs over the group's others
    // (column_widths() made every group wide enough for its label).
    std::string line;
    for (std::size_t c = 0; c < m_columns.size(); ++c) {
        if (c > 0 && m_columns[c].group == m_columns[c - 1].group)
            continue;
        line.resize(column_start(widths, c), ' ');
        line += m_columns[c].group;
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << '\n';
}

void TextTable::print_cells(std::ostream& out, const std::vector<std::string>& cells,
                            const std::vector<std::size_t>& widths) const {
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::size_t fill = widths[c] - cells[c].size();
        const bool last = c + 1 == m_columns.size();
        if (m_columns[c].align == Align::right) {
            pad(out, fill);
            out << cells[c];
        } else {
            out << cells[c];
            if (!last)
                pad(out, fill);
        }
        if (!last)
            pad(out, k_gap);
    }
}

void TextTable::print(std::ostream& out) const {
    const std::vector<std::size_t> widths = column_widths();
    print_groups(out, widths);
    std::vector<std::string> headers;
    for (const TableColumn& column : m_columns)
        headers.push_back(column.header);
    print_cells(out, headers, widths);
    out << '\n';
    for (const Row& row : m_rows) {
        print_cells(out, row.cells, widths);
        out << row.note << '\n';
    }
}

}  // namespace pmc::cli
