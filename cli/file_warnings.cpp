#include "file_warnings.hpp"

#include <ostream>

#include "pmc/io/printable.hpp"

namespace pmc::cli {

void warn_loss(std::ostream& out, std::string_view file, Loss loss, const io::NotKept& items) {
    if (items.empty())
        return;
    out << "warning: " << io::printable(file) << ": "
        << (loss == Loss::not_kept ? "not kept: " : "not written: ")
        << io::printable(io::not_kept_text(items)) << '\n';
}

}  // namespace pmc::cli
