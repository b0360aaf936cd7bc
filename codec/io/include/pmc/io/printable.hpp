#pragma once
// Names and paths as they appear in logs, tables and on the terminal. A file name may hold any
// byte but '/' and NUL: a newline in one must not forge a log line or break a table, and an
// escape sequence must not reach the terminal. Error messages carry names as they are, and
// printable() is applied where text is shown (pmcd's log, pmc's output and its error lines),
// once; it keeps every other character as it is.

#include <string>
#include <string_view>

namespace pmc::io {

// `text` with every control character (C0, DEL, and the C1 range U+0080..U+009F), every byte
// that is not part of valid UTF-8, and the backslash escaped: \n, \t, \r, \\ and \xNN. Text
// without any of them comes back unchanged; the escaped form never contains them.
std::string printable(std::string_view text);

// "'<text>'": how error messages name a file or a name (as it is: see above).
std::string quoted(std::string_view text);

// Whether `text` holds a control character (C0, DEL or C1) or invalid UTF-8: what printable()
// would escape, but for the backslash.
bool has_control_characters(std::string_view text);

}  // namespace pmc::io
