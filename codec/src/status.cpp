#include "pmc/codec/status.hpp"

namespace pmc {

const char* error_code_name(ErrorCode code) {
    switch (code) {
        case ErrorCode::invalid_argument:
            return "invalid argument";
        case ErrorCode::io_error:
            return "i/o error";
        case ErrorCode::no_space:
            return "no space left";
        case ErrorCode::parse_error:
            return "parse error";
        case ErrorCode::invalid_mesh:
            return "invalid mesh";
        case ErrorCode::non_manifold:
            return "non-manifold mesh";
        case ErrorCode::corrupt_stream:
            return "corrupt stream";
        case ErrorCode::truncated_stream:
            return "truncated stream";
        case ErrorCode::unsupported_version:
            return "unsupported stream version";
        case ErrorCode::limit_exceeded:
            return "limit exceeded";
        case ErrorCode::not_found:
            return "not found";
        case ErrorCode::internal:
            return "internal error";
    }
    return "unknown error";
}

}  // namespace pmc
