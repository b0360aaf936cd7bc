#pragma once
// A plain-text table with aligned columns, for `pmc bench`. Columns may carry a group name:
// consecutive columns of the same group get one label above them. A note row aligns its first
// cells like the others and lets the rest of the line run free (used for a row's error).

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace pmc::cli {

enum class Align { left, right };

struct TableColumn {
    std::string group;  // "" for none
    std::string header;
    Align align = Align::right;
};

class TextTable {
  public:
    explicit TextTable(std::vector<TableColumn> columns);

    // Exactly one cell per column (asserted).
    void add_row(std::vector<std::string> cells);
    // At most one cell per column, then `note` after them.
    void add_note_row(std::vector<std::string> cells, std::string note);

    void print(std::ostream& out) const;

  private:
    struct Row {
        std::vector<std::string> cells;
        std::string note;
    };

    std::vector<std::size_t> column_widths() const;
    void print_groups(std::ostream& out, const std::vector<std::size_t>& widths) const;
    void print_cells(std::ostream& out, const std::vector<std::string>& cells,
                     const std::vector<std::size_t>& widths) const;

    std::vector<TableColumn> m_columns;
    std::vector<Row> m_rows;
};

}  // namespace pmc::cli
