#include "attribute_plan.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace pmc::codec {
namespace {

constexpr double k_unit_tolerance = 1e-3;
constexpr std::uint32_t k_max_components = 64;
constexpr std::size_t k_max_text = 1u << 20;
constexpr std::uint32_t k_signed_bias = 0x80000000u;

bool is_float(ScalarType t) {
    return t == ScalarType::f32 || t == ScalarType::f64;
}
bool is_signed(ScalarType t) {
    return t == ScalarType::i8 || t == ScalarType::i16 || t == ScalarType::i32;
}

// The range of an integer type.
void integer_range(ScalarType t, double& lo, double& hi) {
    switch (t) {
        case ScalarType::i8:
            lo = -128, hi = 127;
            return;
        case ScalarType::u8:
            lo = 0, hi = 255;
            return;
        case ScalarType::i16:
            lo = -32768, hi = 32767;
            return;
        case ScalarType::u16:
            lo = 0, hi = 65535;
            return;
        case ScalarType::i32:
            lo = -2147483648.0, hi = 2147483647.0;
            return;
        default:
            lo = 0, hi = 4294967295.0;
            return;
    }
}

// Float bits in an order-preserving unsigned form (negative floats below positive ones), so
// nearby values have nearby codes. std::memcpy rather than std::bit_cast: the viewer's
// WebAssembly toolchain lacks the latter.
std::uint32_t ordered32(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return (b & 0x80000000u) != 0 ? ~b : (b | 0x80000000u);
}
float unordered32(std::uint32_t c) {
    const std::uint32_t b = (c & 0x80000000u) != 0 ? (c & 0x7fffffffu) : ~c;
    float v;
    std::memcpy(&v, &b, sizeof v);
    return v;
}
std::uint64_t ordered64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return (b >> 63) != 0 ? ~b : (b | (1ull << 63));
}
double unordered64(std::uint64_t c) {
    const std::uint64_t b = (c >> 63) != 0 ? (c & ~(1ull << 63)) : ~c;
    double v;
    std::memcpy(&v, &b, sizeof v);
    return v;
}

double sign_of(double v) {
    return v < 0 ? -1.0 : 1.0;
}

std::uint32_t grid_nodes(int bits) {
    return (1u << bits) - 1;  // the largest node
}

bool all_unit(const MeshAttribute& a) {
    for (std::size_t r = 0; r < a.rows(); ++r) {
        const std::span<const double> n = a.row(r);
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(std::fabs(length - 1) <= k_unit_tolerance))
            return false;
    }
    return true;
}

void quantized_range(const MeshAttribute& a, int bits, AttributePlan& plan) {
    plan.min.assign(a.components, 0);
    plan.step.assign(a.components, 0);
    for (std::uint32_t c = 0; c < a.components; ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t r = 0; r < a.rows(); ++r) {
            lo = std::min(lo, a.values[r * a.components + c]);
            hi = std::max(hi, a.values[r * a.components + c]);
        }
        if (a.rows() == 0)
            lo = hi = 0;
        plan.min[c] = lo;
        plan.step[c] = hi > lo ? (hi - lo) / grid_nodes(bits) : 0;
    }
}

Error bad_description(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt attribute description: " + what);
}

Status check_plan(const AttributePlan& p) {
    const AttributeInfo& i = p.info;
    if (i.components == 0 || i.components > k_max_components)
        return bad_description("attribute " + i.name + " has " + std::to_string(i.components) +
                               " components");
    if (!p.component_names.empty() && p.component_names.size() != i.components)
        return bad_description("attribute " + i.name + " names the wrong number of components");
    const bool floating = is_float(i.type);
    switch (i.coding) {
        case AttributeCoding::integer:
            if (floating)
                return bad_description("attribute " + i.name + ": integer coding of floats");
            break;
        case AttributeCoding::quantized:
            if (!floating || i.bits < k_min_attribute_bits || i.bits > k_max_attribute_bits)
                return bad_description("attribute " + i.name + ": bad quantization");
            for (std::uint32_t c = 0; c < i.components; ++c) {
                if (!std::isfinite(p.min[c]) || !std::isfinite(p.step[c]) || p.step[c] < 0)
                    return bad_description("attribute " + i.name + ": bad range");
                // Every node of the grid must be a value of the type: the nodes grow with the
                // code, so the two ends decide (a forged step can reach infinity).
                const double top = p.min[c] + grid_nodes(i.bits) * p.step[c];
                const bool fits = i.type == ScalarType::f32
                                      ? std::isfinite(static_cast<float>(p.min[c])) &&
                                            std::isfinite(static_cast<float>(top))
                                      : std::isfinite(top);
                if (!fits)
                    return bad_description("attribute " + i.name + ": range beyond its type");
            }
            break;
        case AttributeCoding::octahedral:
            if (!floating || i.components != 3 || i.bits < k_min_attribute_bits ||
                i.bits > k_max_attribute_bits)
                return bad_description("attribute " + i.name + ": bad octahedral coding");
            break;
        case AttributeCoding::exact:
            if (!floating)
                return bad_description("attribute " + i.name + ": exact coding of integers");
            break;
    }
    if (i.meaning == AttributeMeaning::label &&
        (i.components != 1 || i.coding != AttributeCoding::integer))
        return bad_description("label attribute " + i.name + " is not one integer");
    if (p.presence && i.scope != AttributeScope::corner)
        return bad_description("attribute " + i.name + ": rows missing outside corner scope");
    return {};
}

bool read_texts(ByteReader& in, std::vector<std::string>& texts) {
    std::uint64_t count;
    if (!in.varint(count) || count > in.remaining())
        return false;
    texts.resize(static_cast<std::size_t>(count));
    for (std::string& t : texts) {
        if (!in.text(t, k_max_text))
            return false;
    }
    return true;
}

void write_texts(const std::vector<std::string>& texts, ByteWriter& out) {
    out.varint(texts.size());
    for (const std::string& t : texts)
        out.text(t);
}

Error bad_attribute(const std::string& name, const MeshAttribute& a, const std::string& what) {
    return make_error(ErrorCode::invalid_mesh,
                      (name.empty() ? "" : name + ": ") + "attribute " + a.name + ": " + what);
}

Status check_values(const MeshAttribute& a, const std::string& name) {
    double lo = -INFINITY, hi = INFINITY;
    if (a.meaning == AttributeMeaning::label) {
        if (a.components != 1 || is_float(a.type))
            return bad_attribute(name, a, "a label attribute is one integer");
        lo = -1;
        hi = static_cast<double>(a.labels.size()) - 1;
    } else if (!is_float(a.type)) {
        integer_range(a.type, lo, hi);
    }
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        const double v = a.values[i];
        const bool whole = is_float(a.type) || std::floor(v) == v;
        if (!std::isfinite(v) || !whole || v < lo || v > hi)
            return bad_attribute(name, a,
                                 "value " + std::to_string(v) + " of row " +
                                     std::to_string(i / a.components) + " does not fit its type");
    }
    return {};
}

}  // namespace

// The octahedral map back to a unit vector: IEEE +, -, *, /, sqrt only.
void octahedral_normal(std::uint32_t qu, std::uint32_t qv, int bits, double n[3]) {
    const double top = grid_nodes(bits);
    const double u = (2.0 * qu - top) / top, v = (2.0 * qv - top) / top;
    double x = u, y = v;
    const double z = 1.0 - std::fabs(u) - std::fabs(v);
    if (z < 0) {
        x = (1.0 - std::fabs(v)) * sign_of(u);
        y = (1.0 - std::fabs(u)) * sign_of(v);
    }
    const double length = std::sqrt(x * x + y * y + z * z);
    n[0] = x / length;
    n[1] = y / length;
    n[2] = z / length;
}

// The grid node whose normal is closest to `row` (the encoder's choice: any arithmetic).
void octahedral_codes(std::span<const double> row, int bits, std::uint32_t& qu, std::uint32_t& qv) {
    const double s = std::fabs(row[0]) + std::fabs(row[1]) + std::fabs(row[2]);
    double u = s > 0 ? row[0] / s : 0, v = s > 0 ? row[1] / s : 0;
    if (s > 0 && row[2] < 0) {
        const double fu = (1.0 - std::fabs(v)) * sign_of(u);
        v = (1.0 - std::fabs(u)) * sign_of(v);
        u = fu;
    }
    const double top = grid_nodes(bits);
    const double gu = (u + 1) / 2 * top, gv = (v + 1) / 2 * top;
    double best = -2;
    for (int du = 0; du < 2; ++du) {
        for (int dv = 0; dv < 2; ++dv) {
            const double cu = std::min(top, std::max(0.0, std::floor(gu) + du));
            const double cv = std::min(top, std::max(0.0, std::floor(gv) + dv));
            double n[3];
            octahedral_normal(static_cast<std::uint32_t>(cu), static_cast<std::uint32_t>(cv), bits,
                              n);
            const double dot = n[0] * row[0] + n[1] * row[1] + n[2] * row[2];
            if (dot > best) {
                best = dot;
                qu = static_cast<std::uint32_t>(cu);
                qv = static_cast<std::uint32_t>(cv);
            }
        }
    }
}

Status check_attributes(const Mesh& mesh, const std::string& name) {
    for (const MeshAttribute& a : mesh.attributes) {
        if (a.components == 0 || a.components > k_max_components)
            return bad_attribute(name, a, std::to_string(a.components) + " components");
        if (!a.component_names.empty() && a.component_names.size() != a.components)
            return bad_attribute(name, a, "names some of its components but not all");
        if (a.values.size() % a.components != 0)
            return bad_attribute(name, a, "values do not make whole rows");
        if (static_cast<std::uint8_t>(a.scope) >
                static_cast<std::uint8_t>(AttributeScope::corner) ||
            static_cast<std::uint8_t>(a.meaning) >
                static_cast<std::uint8_t>(AttributeMeaning::scalar) ||
            static_cast<std::uint8_t>(a.type) > static_cast<std::uint8_t>(ScalarType::f64))
            return bad_attribute(name, a, "unknown scope, meaning or type");
        const std::size_t rows = a.rows();
        if (a.scope == AttributeScope::vertex && rows != mesh.vertex_count())
            return bad_attribute(name, a,
                                 std::to_string(rows) + " rows for " +
                                     std::to_string(mesh.vertex_count()) + " vertices");
        if (a.scope == AttributeScope::face && rows != mesh.face_count())
            return bad_attribute(
                name, a,
                std::to_string(rows) + " rows for " + std::to_string(mesh.face_count()) + " faces");
        if (a.scope == AttributeScope::corner) {
            if (a.corners.size() != mesh.face_indices.size())
                return bad_attribute(name, a,
                                     std::to_string(a.corners.size()) + " corner rows for " +
                                         std::to_string(mesh.face_indices.size()) + " corners");
            for (std::size_t c = 0; c < a.corners.size(); ++c) {
                if (a.corners[c] != MeshAttribute::k_no_row && a.corners[c] >= rows)
                    return bad_attribute(name, a,
                                         "corner " + std::to_string(c) + " names row " +
                                             std::to_string(a.corners[c]) + " of " +
                                             std::to_string(rows));
            }
        } else if (!a.corners.empty()) {
            return bad_attribute(name, a, "corner rows outside corner scope");
        }
        PMC_TRY(check_values(a, name));
    }
    return {};
}

std::uint32_t AttributePlan::channels() const {
    std::uint32_t n = info.components;
    if (info.coding == AttributeCoding::octahedral)
        n = 2;
    else if (info.coding == AttributeCoding::exact && info.type == ScalarType::f64)
        n = 2 * info.components;
    return n + (presence ? 1 : 0);
}

Result<std::vector<AttributePlan>> plan_attributes(const Mesh& mesh, const EncodeOptions& options) {
    for (const int bits : {options.attribute_bits, options.normal_bits}) {
        if (bits < k_min_attribute_bits || bits > k_max_attribute_bits) {
            return make_error(ErrorCode::invalid_argument,
                              "attribute bits must be in " + std::to_string(k_min_attribute_bits) +
                                  ".." + std::to_string(k_max_attribute_bits) + ", got " +
                                  std::to_string(bits));
        }
    }
    std::vector<AttributePlan> plans;
    for (const MeshAttribute& a : mesh.attributes) {
        AttributePlan p;
        p.info.name = a.name;
        p.info.meaning = a.meaning;
        p.info.scope = a.scope;
        p.info.type = a.type;
        p.info.components = a.components;
        p.component_names = a.component_names;
        p.labels = a.labels;
        if (!is_float(a.type)) {
            p.info.coding = AttributeCoding::integer;
        } else if (options.exact_attributes) {
            p.info.coding = AttributeCoding::exact;
        } else if (a.meaning == AttributeMeaning::normal && a.components == 3 && all_unit(a)) {
            p.info.coding = AttributeCoding::octahedral;
            p.info.bits = options.normal_bits;
        } else {
            p.info.coding = AttributeCoding::quantized;
            p.info.bits = options.attribute_bits;
            quantized_range(a, options.attribute_bits, p);
        }
        if (a.scope == AttributeScope::corner) {
            for (const std::uint32_t r : a.corners)
                p.presence = p.presence || r == MeshAttribute::k_no_row;
        }
        plans.push_back(std::move(p));
    }
    return plans;
}

void row_codes(const AttributePlan& plan, std::span<const double> row, bool has_row,
               std::vector<std::uint32_t>& codes) {
    const AttributeInfo& i = plan.info;
    if (plan.presence)
        codes.push_back(has_row ? 1 : 0);
    if (!has_row) {
        codes.insert(codes.end(), plan.channels() - (plan.presence ? 1 : 0), 0);
        return;
    }
    switch (i.coding) {
        case AttributeCoding::integer:
            for (const double v : row) {
                const auto n = static_cast<std::int64_t>(v);
                if (i.meaning == AttributeMeaning::label)
                    codes.push_back(static_cast<std::uint32_t>(n + 1));
                else if (is_signed(i.type))
                    codes.push_back(static_cast<std::uint32_t>(n) + k_signed_bias);
                else
                    codes.push_back(static_cast<std::uint32_t>(n));
            }
            return;
        case AttributeCoding::quantized:
            for (std::uint32_t c = 0; c < i.components; ++c) {
                const double g = plan.step[c] > 0 ? (row[c] - plan.min[c]) / plan.step[c] : 0;
                const double node =
                    std::min<double>(grid_nodes(i.bits), std::max(0.0, std::round(g)));
                codes.push_back(static_cast<std::uint32_t>(node));
            }
            return;
        case AttributeCoding::octahedral: {
            std::uint32_t qu = 0, qv = 0;
            octahedral_codes(row, i.bits, qu, qv);
            codes.push_back(qu);
            codes.push_back(qv);
            return;
        }
        case AttributeCoding::exact:
            for (const double v : row) {
                if (i.type == ScalarType::f32) {
                    codes.push_back(ordered32(static_cast<float>(v)));
                } else {
                    const std::uint64_t o = ordered64(v);
                    codes.push_back(static_cast<std::uint32_t>(o >> 32));
                    codes.push_back(static_cast<std::uint32_t>(o));
                }
            }
            return;
    }
}

bool row_values(const AttributePlan& plan, std::span<const std::uint32_t> codes,
                std::vector<double>& row) {
    const AttributeInfo& i = plan.info;
    row.clear();
    std::size_t at = 0;
    if (plan.presence && codes[at++] == 0)
        return false;
    switch (i.coding) {
        case AttributeCoding::integer:
            for (std::uint32_t c = 0; c < i.components; ++c) {
                const std::uint32_t code = codes[at++];
                if (i.meaning == AttributeMeaning::label)
                    row.push_back(static_cast<double>(code) - 1);
                else if (is_signed(i.type))
                    row.push_back(static_cast<double>(static_cast<std::int64_t>(code) -
                                                      static_cast<std::int64_t>(k_signed_bias)));
                else
                    row.push_back(static_cast<double>(code));
            }
            break;
        case AttributeCoding::quantized:
            for (std::uint32_t c = 0; c < i.components; ++c) {
                const double v = plan.min[c] + codes[at++] * plan.step[c];
                row.push_back(i.type == ScalarType::f32 ? static_cast<float>(v) : v);
            }
            break;
        case AttributeCoding::octahedral: {
            double n[3];
            octahedral_normal(codes[at], codes[at + 1], i.bits, n);
            for (const double v : n)
                row.push_back(i.type == ScalarType::f32 ? static_cast<float>(v) : v);
            break;
        }
        case AttributeCoding::exact:
            for (std::uint32_t c = 0; c < i.components; ++c) {
                if (i.type == ScalarType::f32) {
                    row.push_back(unordered32(codes[at++]));
                } else {
                    const std::uint64_t o =
                        (static_cast<std::uint64_t>(codes[at]) << 32) | codes[at + 1];
                    at += 2;
                    row.push_back(unordered64(o));
                }
            }
            break;
    }
    return true;
}

bool codes_in_range(const AttributePlan& plan, std::span<const std::uint32_t> codes) {
    const AttributeInfo& i = plan.info;
    std::size_t at = 0;
    if (plan.presence && codes[at++] > 1)
        return false;
    switch (i.coding) {
        case AttributeCoding::integer:
            for (std::uint32_t c = 0; c < i.components; ++c) {
                const std::uint32_t code = codes[at++];
                if (i.meaning == AttributeMeaning::label) {
                    if (code > plan.labels.size())
                        return false;
                    continue;
                }
                double lo, hi;
                integer_range(i.type, lo, hi);
                const double v = is_signed(i.type) ? static_cast<double>(code) - k_signed_bias
                                                   : static_cast<double>(code);
                if (v < lo || v > hi)
                    return false;
            }
            return true;
        case AttributeCoding::quantized:
        case AttributeCoding::octahedral:
            for (; at < codes.size(); ++at) {
                if (codes[at] > grid_nodes(i.bits))
                    return false;
            }
            return true;
        case AttributeCoding::exact: {
            std::vector<double> row;
            if (plan.presence && codes[0] == 0)
                return true;
            (void)row_values(plan, codes, row);
            for (const double v : row) {
                if (!std::isfinite(v))
                    return false;
            }
            return true;
        }
    }
    return false;
}

void write_attribute_description(std::span<const AttributePlan> plans,
                                 std::span<const MetadataLine> metadata, ByteWriter& out) {
    out.varint(plans.size());
    for (const AttributePlan& p : plans) {
        const AttributeInfo& i = p.info;
        out.text(i.name);
        out.u8(static_cast<std::uint8_t>(i.meaning));
        out.u8(static_cast<std::uint8_t>(i.scope));
        out.u8(static_cast<std::uint8_t>(i.type));
        out.varint(i.components);
        out.u8(static_cast<std::uint8_t>(i.coding));
        out.u8(static_cast<std::uint8_t>(i.bits));
        out.u8(static_cast<std::uint8_t>((i.progressive ? 1 : 0) | (p.presence ? 2 : 0)));
        write_texts(p.component_names, out);
        write_texts(p.labels, out);
        if (i.coding == AttributeCoding::quantized) {
            for (std::uint32_t c = 0; c < i.components; ++c) {
                out.f64(p.min[c]);
                out.f64(p.step[c]);
            }
        }
    }
    out.varint(metadata.size());
    for (const MetadataLine& line : metadata) {
        out.text(line.keyword);
        out.text(line.text);
    }
}

Status read_attribute_description(ByteReader& in, std::vector<AttributePlan>& plans,
                                  std::vector<MetadataLine>& metadata) {
    std::uint64_t count;
    if (!in.varint(count) || count > in.remaining())
        return bad_description("attribute count");
    plans.resize(static_cast<std::size_t>(count));
    for (AttributePlan& p : plans) {
        AttributeInfo& i = p.info;
        std::uint8_t meaning, scope, type, coding, bits, flags;
        std::uint64_t components;
        if (!in.text(i.name, k_max_text) || !in.u8(meaning) || !in.u8(scope) || !in.u8(type) ||
            !in.varint(components) || !in.u8(coding) || !in.u8(bits) || !in.u8(flags) ||
            !read_texts(in, p.component_names) || !read_texts(in, p.labels))
            return bad_description("truncated");
        if (meaning > static_cast<std::uint8_t>(AttributeMeaning::scalar) ||
            scope > static_cast<std::uint8_t>(AttributeScope::corner) ||
            type > static_cast<std::uint8_t>(ScalarType::f64) ||
            coding > static_cast<std::uint8_t>(AttributeCoding::exact) || flags > 3 ||
            components > k_max_components)
            return bad_description("attribute " + i.name + ": unknown kind");
        i.meaning = static_cast<AttributeMeaning>(meaning);
        i.scope = static_cast<AttributeScope>(scope);
        i.type = static_cast<ScalarType>(type);
        i.components = static_cast<std::uint32_t>(components);
        i.coding = static_cast<AttributeCoding>(coding);
        i.bits = bits;
        i.progressive = (flags & 1) != 0;
        p.presence = (flags & 2) != 0;
        if (i.coding == AttributeCoding::quantized) {
            p.min.resize(i.components);
            p.step.resize(i.components);
            for (std::uint32_t c = 0; c < i.components; ++c) {
                if (!in.f64(p.min[c]) || !in.f64(p.step[c]))
                    return bad_description("truncated");
            }
        }
        PMC_TRY(check_plan(p));
    }
    if (!in.varint(count) || count > in.remaining())
        return bad_description("metadata line count");
    metadata.resize(static_cast<std::size_t>(count));
    for (MetadataLine& line : metadata) {
        if (!in.text(line.keyword, k_max_text) || !in.text(line.text, k_max_text))
            return bad_description("truncated metadata line");
    }
    return {};
}

MeshAttribute empty_attribute(const AttributePlan& plan) {
    MeshAttribute a;
    a.name = plan.info.name;
    a.meaning = plan.info.meaning;
    a.scope = plan.info.scope;
    a.type = plan.info.type;
    a.components = plan.info.components;
    a.component_names = plan.component_names;
    a.labels = plan.labels;
    return a;
}

}  // namespace pmc::codec
