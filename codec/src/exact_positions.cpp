#include "exact_positions.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include "models.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

constexpr int k_max_exponent = 22;  // 10^0 .. 10^22 are exact doubles
constexpr int k_max_digits = 15;    // every 15-digit count is below 2^50
constexpr std::int64_t k_max_count = std::int64_t{1} << 53;

constexpr std::array<double, k_max_exponent + 1> k_powers_of_ten = [] {
    std::array<double, k_max_exponent + 1> powers{};
    double power = 1;
    for (double& p : powers) {
        p = power;
        power *= 10;
    }
    return powers;
}();

// The coding and its parameter (D or P), as the stream's first bytes give them.
struct Layout {
    ExactCoding coding = ExactCoding::float64;
    int parameter = 0;
};

bool is_decimal(ExactCoding coding) {
    return coding == ExactCoding::fixed_decimals || coding == ExactCoding::significant_digits;
}

// ---- Numbers: integer arithmetic and single IEEE operations on exact operands only.

// std::bit_cast, which the viewer's WebAssembly toolchain (libc++ 14) lacks.
template <typename To, typename From>
To bit_copy(From from) {
    static_assert(sizeof(To) == sizeof(From));
    To to;
    std::memcpy(&to, &from, sizeof to);
    return to;
}

bool same_bits(double a, double b) {
    return bit_copy<std::uint64_t>(a) == bit_copy<std::uint64_t>(b);
}

// Bit patterns mapped to unsigned integers in the order of the values they stand for
// (-0 just below +0), so that the difference of two is how many values lie between them.
std::uint64_t ordered64(double v) {
    const auto bits = bit_copy<std::uint64_t>(v);
    return (bits >> 63) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
}
double from_ordered64(std::uint64_t o) {
    return bit_copy<double>((o >> 63) != 0 ? o & ~(std::uint64_t{1} << 63) : ~o);
}
std::uint32_t ordered32(float v) {
    const auto bits = bit_copy<std::uint32_t>(v);
    return (bits >> 31) != 0 ? ~bits : bits | (std::uint32_t{1} << 31);
}
float from_ordered32(std::uint32_t o) {
    return bit_copy<float>((o >> 31) != 0 ? o & ~(std::uint32_t{1} << 31) : ~o);
}

bool is_float32(double v) {
    constexpr double k_largest = std::numeric_limits<float>::max();
    return std::abs(v) <= k_largest && same_bits(static_cast<double>(static_cast<float>(v)), v);
}

// k * 10^e, the nearest double: k (|k| <= 2^53) and 10^|e| (|e| <= 22) are exact doubles, so
// the one correctly rounded operation rounds the exact decimal.
double decimal_value(std::int64_t k, int e) {
    const double count = static_cast<double>(k);
    return e < 0 ? count / k_powers_of_ten[-e] : count * k_powers_of_ten[e];
}

// round(x / 10^e), clamped to [-2^53, 2^53]: the prediction of a count (and the encoder's
// candidate for one).
std::int64_t nearest_count(double x, int e) {
    const double scaled = e < 0 ? x * k_powers_of_ten[-e] : x / k_powers_of_ten[e];
    const double rounded = std::floor(scaled + 0.5);
    const double limit = static_cast<double>(k_max_count);
    if (!(rounded > -limit))  // NaN too, though callers pass finite values
        return -k_max_count;
    return static_cast<std::int64_t>(std::min(rounded, limit));
}

// floor(log10 m) for m >= 0, clamped to [-23, 22] (-23 for 0 and what lies below 10^-22).
int decimal_magnitude(double m) {
    if (m >= 1) {
        int i = 0;
        while (i < k_max_exponent && m >= k_powers_of_ten[i + 1])
            ++i;
        return i;
    }
    for (int j = 1; j <= k_max_exponent; ++j) {
        if (m * k_powers_of_ten[j] >= 1)
            return -j;
    }
    return -k_max_exponent - 1;
}

// The exponent a coordinate predicted at `predicted` is expected to be written with.
int expected_exponent(const Layout& layout, double predicted) {
    const int e = layout.coding == ExactCoding::fixed_decimals
                      ? -layout.parameter
                      : decimal_magnitude(std::abs(predicted)) - (layout.parameter - 1);
    return std::clamp(e, -k_max_exponent, k_max_exponent);
}

struct Decimal {
    std::int64_t count = 0;
    int exponent = 0;
};

// v (non-zero) as k * 10^e at exponent e, if some k with |k| <= 2^53 reaches it exactly. k
// is taken as round(v / 10^e), which is the count whenever |k| < 2^51; above that a
// representation may be missed and v escaped: larger, never wrong.
std::optional<Decimal> decimal_at(double v, int e) {
    const std::int64_t k = nearest_count(v, e);
    if (k != 0 && same_bits(decimal_value(k, e), v))
        return Decimal{k, e};
    return std::nullopt;
}

// The largest exponent at which v (non-zero) is a decimal of at most 15 digits, if any.
// Nothing coarser than 10^(magnitude + 1) reaches v, and what k * 10^e reaches, 10k *
// 10^(e-1) reaches too: so v is a decimal at the finest exponent with counts below 10^15 if
// it is one at all, and the exponents that reach it form a range, searched by bisection.
// Counts stay below 2^50, where decimal_at() finds every representation.
std::optional<int> coarsest_exponent(double v) {
    const int magnitude = decimal_magnitude(std::abs(v));
    int finest = std::max(magnitude - (k_max_digits - 1), -k_max_exponent);
    int coarsest = std::min(magnitude + 1, k_max_exponent);
    if (finest > coarsest || !decimal_at(v, finest))
        return std::nullopt;
    while (finest < coarsest) {  // v is a decimal at `finest`; the answer is in [finest, coarsest]
        const int middle = finest + (coarsest - finest + 1) / 2;
        if (decimal_at(v, middle))
            finest = middle;
        else
            coarsest = middle - 1;
    }
    return finest;
}

// ---- Symbols.

struct WideModel {
    UnsignedModel high;
    UnsignedModel low;
    BitModel negative;
};

struct AxisModels {
    WideModel pattern;  // float32, float64 and escaped values
    BitModel escaped;
    SignedModel exponent_shift;
    WideModel count;
    BitModel negative_zero;
};

// A 64-bit two's-complement value as sign and magnitude: residuals of float64 patterns span
// 2^64, and wrap (the decoder adds them modulo 2^64).
template <typename Coder>
bool code_wide(Coder& coder, WideModel& model, std::uint64_t& value) {
    int negative = 0;
    std::uint64_t magnitude = value;
    if constexpr (!Coder::k_decoding) {
        negative = static_cast<std::int64_t>(value) < 0 ? 1 : 0;
        magnitude = negative != 0 ? 0 - value : value;
    }
    auto high = static_cast<std::uint32_t>(magnitude >> 32);
    auto low = static_cast<std::uint32_t>(magnitude);
    if (!coder.uint(model.high, high))
        return false;
    if (!(high == 0 ? coder.uint(model.low, low) : coder.raw_bits(32, low)))
        return false;
    magnitude = (static_cast<std::uint64_t>(high) << 32) | low;
    if (magnitude != 0 && !coder.bit(model.negative, negative))
        return false;
    if constexpr (Coder::k_decoding)
        value = negative != 0 ? 0 - magnitude : magnitude;
    return true;
}

// The float nearest a prediction; beyond the floats' range, the largest float of its sign
// (converting a double outside that range to float is undefined in C++).
float float32_prediction(double predicted) {
    constexpr double k_largest = std::numeric_limits<float>::max();
    return static_cast<float>(std::clamp(predicted, -k_largest, k_largest));
}

std::uint64_t float32_residual(double v, double predicted) {
    const auto from = static_cast<std::int64_t>(ordered32(float32_prediction(predicted)));
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(ordered32(static_cast<float>(v))) -
                                      from);
}

// What the analysis found for each coordinate: the coarsest exponent at which it is a decimal,
// or one of these.
constexpr std::int8_t k_zero_form = INT8_MAX;
constexpr std::int8_t k_no_form = INT8_MIN;

void encode_decimal(SymbolWriter& writer, AxisModels& models, const Layout& layout, double v,
                    double predicted, std::int8_t form) {
    const int expected = expected_exponent(layout, predicted);
    std::optional<Decimal> decimal;
    if (form == k_zero_form)
        decimal = Decimal{0, expected};
    else if (form != k_no_form)
        decimal = decimal_at(v, std::min<int>(expected, form));
    int escaped = decimal ? 0 : 1;
    writer.bit(models.escaped, escaped);
    if (!decimal) {
        std::uint64_t residual = ordered64(v) - ordered64(predicted);
        code_wide(writer, models.pattern, residual);
        return;
    }
    std::int32_t shift = decimal->exponent - expected;
    writer.sint(models.exponent_shift, shift);
    std::uint64_t residual =
        static_cast<std::uint64_t>(decimal->count - nearest_count(predicted, decimal->exponent));
    code_wide(writer, models.count, residual);
    if (decimal->count == 0) {
        int negative = std::signbit(v) ? 1 : 0;
        writer.bit(models.negative_zero, negative);
    }
}

void encode_coordinate(SymbolWriter& writer, AxisModels& models, const Layout& layout, double v,
                       double predicted, std::int8_t form) {
    std::uint64_t residual = 0;
    switch (layout.coding) {
        case ExactCoding::float32:
            residual = float32_residual(v, predicted);
            code_wide(writer, models.pattern, residual);
            return;
        case ExactCoding::float64:
            residual = ordered64(v) - ordered64(predicted);
            code_wide(writer, models.pattern, residual);
            return;
        default:
            encode_decimal(writer, models, layout, v, predicted, form);
    }
}

Error corrupt(const std::string& problem) {
    return make_error(ErrorCode::corrupt_stream, "exact positions: " + problem);
}

// A coordinate's problem; decode_exact_positions() names the coordinate.
Error bad_coordinate(const char* problem) {
    return make_error(ErrorCode::corrupt_stream, problem);
}

Result<double> decode_decimal(SymbolReader& reader, AxisModels& models, const Layout& layout,
                              double predicted) {
    int escaped = 0;
    std::int32_t shift = 0;
    std::uint64_t residual = 0;
    if (!reader.bit(models.escaped, escaped))
        return bad_coordinate("payload ends early");
    if (escaped != 0) {
        if (!code_wide(reader, models.pattern, residual))
            return bad_coordinate("payload ends early");
        return from_ordered64(ordered64(predicted) + residual);
    }
    if (!reader.sint(models.exponent_shift, shift) || !code_wide(reader, models.count, residual))
        return bad_coordinate("payload ends early");
    const std::int64_t exponent = std::int64_t{expected_exponent(layout, predicted)} + shift;
    if (exponent < -k_max_exponent || exponent > k_max_exponent)
        return bad_coordinate("decimal exponent out of range");
    const int e = static_cast<int>(exponent);
    const auto offset = static_cast<std::int64_t>(residual);
    const std::int64_t from = nearest_count(predicted, e);  // |from| <= 2^53: no overflow
    if (offset < -2 * k_max_count || offset > 2 * k_max_count ||
        std::abs(from + offset) > k_max_count)
        return bad_coordinate("decimal count out of range");
    const std::int64_t k = from + offset;
    if (k != 0)
        return decimal_value(k, e);
    int negative = 0;
    if (!reader.bit(models.negative_zero, negative))
        return bad_coordinate("payload ends early");
    return negative != 0 ? -0.0 : 0.0;
}

Result<double> decode_coordinate(SymbolReader& reader, AxisModels& models, const Layout& layout,
                                 double predicted) {
    std::uint64_t residual = 0;
    switch (layout.coding) {
        case ExactCoding::float32: {
            if (!code_wide(reader, models.pattern, residual))
                return bad_coordinate("payload ends early");
            const std::uint64_t o = ordered32(float32_prediction(predicted)) + residual;
            if (o > 0xFFFFFFFFu)
                return bad_coordinate("float32 pattern out of range");
            return static_cast<double>(from_ordered32(static_cast<std::uint32_t>(o)));
        }
        case ExactCoding::float64:
            if (!code_wide(reader, models.pattern, residual))
                return bad_coordinate("payload ends early");
            return from_ordered64(ordered64(predicted) + residual);
        default:
            return decode_decimal(reader, models, layout, predicted);
    }
}

// ---- Layouts.

// The decimal form of every coordinate (3 per vertex), and how many coordinates need each
// number of decimals and of significant digits.
struct DecimalForms {
    std::vector<std::int8_t> coarsest;
    std::array<std::size_t, k_max_exponent + 1> decimals{};
    std::array<std::size_t, k_max_digits + 1> digits{};
};

DecimalForms analyse_decimals(std::span<const Vec3d> exact) {
    DecimalForms forms;
    forms.coarsest.reserve(3 * exact.size());
    for (const Vec3d& p : exact) {
        for (double v : p) {
            const std::optional<int> e = v == 0 ? std::nullopt : coarsest_exponent(v);
            forms.coarsest.push_back(v == 0 ? k_zero_form
                                     : e    ? static_cast<std::int8_t>(*e)
                                            : k_no_form);
            if (!e)
                continue;
            const int digits = decimal_magnitude(std::abs(v)) - *e + 1;
            ++forms.decimals[std::clamp(-*e, 0, k_max_exponent)];
            ++forms.digits[std::clamp(digits, 1, k_max_digits)];
        }
    }
    return forms;
}

// The parameter (from `lowest` on) that minimises an estimate of the coded size: a coordinate
// that needs j decimals (or digits) costs log2(10) bits per digit of max(parameter, j), and
// one with j above the parameter also its exponent shift (a few bits while shifts are rare).
int cheapest_parameter(std::span<const std::size_t> needed, int lowest) {
    constexpr double k_digit_bits = 3.32;
    constexpr double k_shift_bits = 4;
    int best = lowest;
    double best_bits = 0;
    for (int parameter = lowest; parameter < static_cast<int>(needed.size()); ++parameter) {
        double bits = 0;
        for (int j = lowest; j < static_cast<int>(needed.size()); ++j) {
            const double per_coordinate =
                k_digit_bits * std::max(parameter, j) + (j > parameter ? k_shift_bits : 0);
            bits += per_coordinate * static_cast<double>(needed[j]);
        }
        if (parameter == lowest || bits < best_bits) {
            best = parameter;
            best_bits = bits;
        }
    }
    return best;
}

std::vector<std::uint8_t> encode_layout(std::span<const Vec3d> exact,
                                        std::span<const Vec3d> predicted, const Layout& layout,
                                        const DecimalForms& forms) {
    SymbolWriter writer;
    std::array<AxisModels, 3> models{};
    const bool decimal = is_decimal(layout.coding);
    for (std::size_t i = 0; i < exact.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            const std::int8_t form = decimal ? forms.coarsest[3 * i + a] : k_no_form;
            encode_coordinate(writer, models[a], layout, exact[i][a], predicted[i][a], form);
        }
    }
    std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(layout.coding)};
    if (decimal)
        bytes.push_back(static_cast<std::uint8_t>(layout.parameter));
    const std::vector<std::uint8_t> payload = writer.encoder().finish();
    bytes.insert(bytes.end(), payload.begin(), payload.end());
    return bytes;
}

Result<Layout> read_layout(ByteReader& reader) {
    std::uint8_t coding = 0;
    std::uint8_t parameter = 0;
    if (!reader.u8(coding))
        return corrupt("missing coding");
    Layout layout{static_cast<ExactCoding>(coding), 0};
    if (coding < static_cast<std::uint8_t>(ExactCoding::float32) ||
        coding > static_cast<std::uint8_t>(ExactCoding::significant_digits))
        return corrupt("unknown coding " + std::to_string(coding));
    if (!is_decimal(layout.coding))
        return layout;
    if (!reader.u8(parameter))
        return corrupt("missing decimal parameter");
    layout.parameter = parameter;
    const bool fixed = layout.coding == ExactCoding::fixed_decimals;
    if (fixed ? parameter > k_max_exponent : parameter < 1 || parameter > k_max_digits)
        return corrupt("decimal parameter " + std::to_string(parameter) + " out of range");
    return layout;
}

bool all_float32(std::span<const Vec3d> exact) {
    return std::all_of(exact.begin(), exact.end(), [](const Vec3d& p) {
        return is_float32(p[0]) && is_float32(p[1]) && is_float32(p[2]);
    });
}

// Float32 residuals count float32 steps, float64 ones double steps (2^29 times finer), so
// float32 is always the smaller of the two where it applies; a decimal coding with half its
// coordinates escaped (coded as float64) is not worth trying beside it. Where every
// coordinate is a decimal of at most 15 digits, float64 is not worth trying either: such a
// count steps at least 4 times coarser than a double's last bit.
std::vector<Layout> automatic_layouts(std::span<const Vec3d> exact, const DecimalForms& forms,
                                      std::array<Layout, 2> decimal) {
    const auto escaped = static_cast<std::size_t>(
        std::count(forms.coarsest.begin(), forms.coarsest.end(), k_no_form));
    if (!all_float32(exact)) {
        if (escaped == 0)
            return {decimal[0], decimal[1]};
        return {Layout{ExactCoding::float64, 0}, decimal[0], decimal[1]};
    }
    if (2 * escaped >= forms.coarsest.size())
        return {Layout{ExactCoding::float32, 0}};
    return {Layout{ExactCoding::float32, 0}, decimal[0], decimal[1]};
}

// The layouts `coding` stands for: automatic is every one that applies.
std::vector<Layout> candidate_layouts(std::span<const Vec3d> exact, ExactCoding coding,
                                      const DecimalForms& forms) {
    const Layout fixed{ExactCoding::fixed_decimals, cheapest_parameter(forms.decimals, 0)};
    const Layout significant{ExactCoding::significant_digits, cheapest_parameter(forms.digits, 1)};
    switch (coding) {
        case ExactCoding::automatic:
            return automatic_layouts(exact, forms, {fixed, significant});
        case ExactCoding::fixed_decimals:
            return {fixed};
        case ExactCoding::significant_digits:
            return {significant};
        default:
            return {Layout{coding, 0}};
    }
}

bool all_finite(std::span<const Vec3d> points) {
    return std::all_of(points.begin(), points.end(), [](const Vec3d& p) {
        return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    });
}

}  // namespace

Status encode_exact_positions(std::span<const Vec3d> exact, std::span<const Vec3d> predicted,
                              ExactCoding coding, ByteWriter& out) {
    if (exact.size() != predicted.size())
        return make_error(ErrorCode::invalid_argument,
                          "exact positions: " + std::to_string(exact.size()) + " coordinates for " +
                              std::to_string(predicted.size()) + " predicted positions");
    if (!all_finite(exact) || !all_finite(predicted))
        return make_error(ErrorCode::invalid_argument,
                          "exact positions: a coordinate is not finite");
    if (coding == ExactCoding::float32 && !all_float32(exact))
        return make_error(ErrorCode::invalid_argument,
                          "exact positions: float32 asked for, but a coordinate is not a float32");
    const bool decimal = coding == ExactCoding::automatic || is_decimal(coding);
    const DecimalForms forms = decimal ? analyse_decimals(exact) : DecimalForms{};
    std::vector<std::uint8_t> best;
    for (const Layout& layout : candidate_layouts(exact, coding, forms)) {
        std::vector<std::uint8_t> bytes = encode_layout(exact, predicted, layout, forms);
        if (best.empty() || bytes.size() < best.size())
            best = std::move(bytes);
    }
    out.bytes(best);
    return {};
}

Result<std::vector<Vec3d>> decode_exact_positions(std::span<const std::uint8_t> bytes,
                                                  std::span<const Vec3d> predicted) {
    ByteReader header(bytes);
    PMC_TRY_ASSIGN(const Layout layout, read_layout(header));
    SymbolReader reader(bytes.subspan(header.position()));
    std::array<AxisModels, 3> models{};
    std::vector<Vec3d> exact(predicted.size());
    for (std::size_t i = 0; i < predicted.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            const Result<double> v = decode_coordinate(reader, models[a], layout, predicted[i][a]);
            const char* problem = !v.ok()              ? v.error().message.c_str()
                                  : !std::isfinite(*v) ? "not finite"
                                                       : nullptr;
            if (problem != nullptr)
                return corrupt("vertex " + std::to_string(i) + " axis " + "xyz"[a] + ": " +
                               problem);
            exact[i][a] = *v;
        }
    }
    return exact;
}

}  // namespace pmc::codec
