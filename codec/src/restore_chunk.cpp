#include "restore_chunk.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <string>

#include "byte_io.hpp"
#include "exact_positions.hpp"
#include "face_cycles.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint32_t k_none = std::numeric_limits<std::uint32_t>::max();
// A binary decision costs at least -log2(4095/4096) bits (range_coder.hpp), so a byte holds at
// most about 22,700 of them, and every coded index takes one or more: a chunk claiming more
// indices than this many per byte is forged, and the bound never refuses a valid one.
constexpr std::uint64_t k_max_indices_per_byte = 32768;

Error corrupt(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "restore LOD: " + what);
}

// Groups of two or more decoded vertices at bit-identical positions, in the order of the
// positions' bits; members by decoded number.
struct Coincidences {
    std::vector<std::uint32_t> members;
    std::vector<std::uint32_t> starts{0};  // group g is members[starts[g] .. starts[g + 1])
};

// Only a surface with copies has stitches (each merges a decoded vertex into another), so with
// as many outputs as decoded vertices there are no groups: nothing is sorted or coded.
Coincidences coincident_vertices(std::span<const Vec3d> positions, std::uint64_t outputs) {
    if (outputs >= positions.size())
        return {};
    using Bits = std::array<std::uint64_t, 3>;
    auto bits = [&](std::uint32_t v) {
        Bits b;
        std::memcpy(b.data(), positions[v].data(), sizeof b);  // std::bit_cast: not in em++
        return b;
    };
    std::vector<std::uint32_t> order(positions.size());
    for (std::uint32_t v = 0; v < order.size(); ++v)
        order[v] = v;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        const Bits pa = bits(a), pb = bits(b);
        return pa != pb ? pa < pb : a < b;
    });
    Coincidences out;
    for (std::size_t i = 0; i < order.size();) {
        std::size_t j = i + 1;
        while (j < order.size() && bits(order[j]) == bits(order[i]))
            ++j;
        if (j - i >= 2) {
            out.members.insert(out.members.end(), order.begin() + i, order.begin() + j);
            out.starts.push_back(static_cast<std::uint32_t>(out.members.size()));
        }
        i = j;
    }
    return out;
}

struct RestoreModels {
    BitModel own_vertex;    // 1: a coincident vertex is an input vertex of its own
    UnsignedModel earlier;  // which of its group's earlier input vertices, when several
    UnsignedModel count, degree;
    SignedModel first_index, next_index;
    UnsignedModel repeats;  // of one surface face
    BitModel reversed;      // a repeat runs the other way round
    BitModel flipped;       // a surface face runs against the input
};

// member_class[i]: the input vertex members[i] is, as the index of its first appearance in
// its group (encoder: given; decoder: decoded).
template <typename Coder>
bool code_stitches(Coder& c, RestoreModels& m, const Coincidences& g,
                   std::vector<std::uint32_t>& member_class) {
    for (std::size_t group = 0; group + 1 < g.starts.size(); ++group) {
        std::uint32_t classes = 1;
        member_class[g.starts[group]] = 0;
        for (std::uint32_t i = g.starts[group] + 1; i < g.starts[group + 1]; ++i) {
            int own = Coder::k_decoding ? 0 : (member_class[i] == classes ? 1 : 0);
            if (!c.bit(m.own_vertex, own))
                return false;
            if (own) {
                member_class[i] = classes++;
                continue;
            }
            std::uint32_t which = Coder::k_decoding ? 0 : member_class[i];
            if (classes > 1 && !c.uint(m.earlier, which))
                return false;
            if (which >= classes)
                return false;
            member_class[i] = which;
        }
    }
    return true;
}

// The output number of every decoded vertex: the first decoded vertex of each input vertex
// gets the next number, the others their first's.
std::vector<std::uint32_t> output_numbers(std::size_t decoded, const Coincidences& g,
                                          const std::vector<std::uint32_t>& member_class,
                                          std::uint32_t& outputs) {
    std::vector<std::uint32_t> merged_into(decoded, k_none);
    std::vector<std::uint32_t> first_of_class;
    for (std::size_t group = 0; group + 1 < g.starts.size(); ++group) {
        first_of_class.clear();
        for (std::uint32_t i = g.starts[group]; i < g.starts[group + 1]; ++i) {
            if (member_class[i] == first_of_class.size())
                first_of_class.push_back(g.members[i]);
            else
                merged_into[g.members[i]] = first_of_class[member_class[i]];
        }
    }
    std::vector<std::uint32_t> number(decoded);
    outputs = 0;
    for (std::size_t d = 0; d < decoded; ++d)  // members ascend: a first comes before the rest
        number[d] = merged_into[d] == k_none ? outputs++ : number[merged_into[d]];
    return number;
}

// One index, as a difference from `previous` (modulo 2^32, so any index round-trips).
template <typename Coder>
bool code_index(Coder& c, SignedModel& m, std::uint32_t& value, std::uint32_t previous,
                std::uint32_t vertex_count) {
    auto delta = static_cast<std::int32_t>(value - previous);
    if (!c.sint(m, delta))
        return false;
    value = previous + static_cast<std::uint32_t>(delta);
    return value < vertex_count;
}

// Compressed-row lists (loose faces, lines); `budget` bounds the decoded indices. The decoder
// grows its lists one decoded index at a time, never by a count the stream claims, so memory
// follows the bytes actually decoded.
template <typename Coder>
bool code_lists(Coder& c, RestoreModels& m, std::vector<std::uint32_t>& offsets,
                std::vector<std::uint32_t>& indices, std::uint32_t vertex_count,
                std::uint64_t& budget) {
    auto count = static_cast<std::uint32_t>(offsets.size() - 1);
    if (!c.uint(m.count, count) || count > budget)
        return false;
    budget -= count;
    std::uint32_t previous_first = 0;
    for (std::uint32_t e = 0; e < count; ++e) {
        std::uint32_t degree = Coder::k_decoding ? 0 : offsets[e + 1] - offsets[e];
        if (!c.uint(m.degree, degree) || degree > budget)
            return false;
        budget -= degree;
        const std::size_t begin = Coder::k_decoding ? indices.size() : offsets[e];
        for (std::uint32_t i = 0; i < degree; ++i) {
            SignedModel& model = i == 0 ? m.first_index : m.next_index;
            const std::uint32_t previous = i == 0 ? previous_first : indices[begin + i - 1];
            std::uint32_t value = Coder::k_decoding ? 0 : indices[begin + i];
            if (!code_index(c, model, value, previous, vertex_count))
                return false;
            if constexpr (Coder::k_decoding)
                indices.push_back(value);
        }
        if constexpr (Coder::k_decoding)
            offsets.push_back(static_cast<std::uint32_t>(indices.size()));
        if (degree > 0)
            previous_first = indices[begin];
    }
    return true;
}

template <typename Coder>
bool code_points(Coder& c, RestoreModels& m, std::vector<std::uint32_t>& points,
                 std::uint32_t vertex_count, std::uint64_t& budget) {
    auto count = static_cast<std::uint32_t>(points.size());
    if (!c.uint(m.count, count) || count > budget)
        return false;
    budget -= count;
    std::uint32_t previous = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
        std::uint32_t value = Coder::k_decoding ? 0 : points[i];
        if (!code_index(c, m.next_index, value, previous, vertex_count))
            return false;
        if constexpr (Coder::k_decoding)
            points.push_back(value);
        previous = value;
    }
    return true;
}

// The repeated faces: for each surface face in cycle order (face_cycles.hpp), how many
// repeats it has (count), and for each, in that order, whether it runs the other way round.
struct Repeats {
    std::vector<std::uint32_t> count;  // by position in cycle order
    std::vector<std::uint8_t> reversed;
};

template <typename Coder>
bool code_repeats(Coder& c, RestoreModels& m, std::size_t surface_faces, Repeats& r,
                  std::uint64_t& budget) {
    auto total = static_cast<std::uint32_t>(r.reversed.size());
    if (!c.uint(m.count, total) || total > budget)
        return false;
    budget -= total;
    if (total == 0)
        return true;
    if constexpr (Coder::k_decoding)
        r.count.assign(surface_faces, 0);
    std::uint64_t left = total;
    std::size_t at = 0;
    for (std::size_t i = 0; i < surface_faces; ++i) {
        std::uint32_t n = r.count[i];
        if (!c.uint(m.repeats, n) || n > left)
            return false;
        left -= n;
        r.count[i] = n;
        for (std::uint32_t k = 0; k < n; ++k, ++at) {
            int reversed = Coder::k_decoding ? 0 : r.reversed[at];
            if (!c.bit(m.reversed, reversed))
                return false;
            if constexpr (Coder::k_decoding)
                r.reversed.push_back(static_cast<std::uint8_t>(reversed));
        }
    }
    return left == 0;
}

// Which surface faces the cut flipped, by position in cycle order (flipped[i]).
template <typename Coder>
bool code_flips(Coder& c, RestoreModels& m, std::vector<std::uint8_t>& flipped,
                std::size_t surface_faces, std::uint64_t& budget) {
    std::uint32_t total = 0;
    if constexpr (!Coder::k_decoding) {
        for (const std::uint8_t f : flipped)
            total += f;
    }
    if (!c.uint(m.count, total) || total > surface_faces)
        return false;
    if constexpr (Coder::k_decoding)
        flipped.assign(total == 0 ? 0 : surface_faces, 0);
    if (total == 0)
        return true;
    if (surface_faces > budget)
        return false;
    budget -= surface_faces;
    std::uint32_t seen = 0;
    for (std::size_t i = 0; i < surface_faces; ++i) {
        int bit = flipped[i];
        if (!c.bit(m.flipped, bit))
            return false;
        flipped[i] = static_cast<std::uint8_t>(bit);
        seen += static_cast<std::uint32_t>(bit);
    }
    return seen == total;
}

// The surface's faces 0 .. surface_faces - 1 of `mesh`, in cycle order.
std::vector<std::uint32_t> cycle_order(const Mesh& mesh, std::size_t surface_faces) {
    std::vector<std::uint32_t> order(surface_faces);
    for (std::uint32_t f = 0; f < order.size(); ++f)
        order[f] = f;
    sort_by_cycle(mesh, order);
    return order;
}

// The encoder's side: `surface` holds the surface faces over output numbers, surface face s
// being input face surface_faces[s].
Repeats input_repeats(const Mesh& input, const Mesh& surface,
                      std::span<const std::uint32_t> surface_faces,
                      std::span<const std::pair<std::uint32_t, std::uint32_t>> repeated,
                      const std::vector<std::uint32_t>& output_of_input) {
    Repeats r;
    if (repeated.empty())
        return r;
    std::vector<std::uint32_t> start(input.face_count() + 1, 0);  // repeats by their first
    for (const auto& [face, first] : repeated)
        ++start[first + 1];
    for (std::size_t f = 0; f < input.face_count(); ++f)
        start[f + 1] += start[f];
    std::vector<std::uint32_t> by_first(repeated.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& [face, first] : repeated)
        by_first[fill[first]++] = face;
    const std::vector<std::uint32_t> order = cycle_order(surface, surface.face_count());
    std::vector<std::uint32_t> cycle;
    for (const std::uint32_t s : order) {
        const std::uint32_t first = surface_faces[s];
        r.count.push_back(start[first + 1] - start[first]);
        const bool first_backwards = unoriented_reading(surface.face(s)).backwards;
        for (std::uint32_t k = start[first]; k < start[first + 1]; ++k) {
            cycle.clear();
            for (const std::uint32_t v : input.face(by_first[k]))
                cycle.push_back(output_of_input[v]);
            r.reversed.push_back(unoriented_reading(cycle).backwards != first_backwards ? 1 : 0);
        }
    }
    return r;
}

// The decoder's side: appends the repeats of `mesh`'s first surface_faces faces.
void append_repeats(const Repeats& r, std::span<const std::uint32_t> order, Mesh& mesh) {
    std::vector<std::uint32_t> face;
    std::size_t at = 0;
    std::vector<std::uint32_t> source;  // a copy: adding faces moves the mesh's indices
    for (std::size_t i = 0; i < r.count.size(); ++i) {
        if (r.count[i] > 0)
            source.assign(mesh.face(order[i]).begin(), mesh.face(order[i]).end());
        for (std::uint32_t k = 0; k < r.count[i]; ++k, ++at) {
            face = source;
            if (r.reversed[at])
                std::reverse(face.begin(), face.end());
            mesh.add_face(face);
        }
    }
}

// The loose faces, lines and points over output numbers.
struct Elements {
    std::vector<std::uint32_t> face_offsets{0}, face_indices;
    std::vector<std::uint32_t> line_offsets{0}, line_indices;
    std::vector<std::uint32_t> points;
};

template <typename Coder>
bool code_elements(Coder& c, RestoreModels& m, Elements& e, std::uint32_t vertex_count,
                   std::uint64_t& budget) {
    return code_lists(c, m, e.face_offsets, e.face_indices, vertex_count, budget) &&
           code_lists(c, m, e.line_offsets, e.line_indices, vertex_count, budget) &&
           code_points(c, m, e.points, vertex_count, budget);
}

Elements output_elements(const Mesh& input, std::span<const std::uint32_t> loose_faces,
                         const std::vector<std::uint32_t>& output_of_input) {
    Elements e;
    for (const std::uint32_t f : loose_faces) {
        for (const std::uint32_t v : input.face(f))
            e.face_indices.push_back(output_of_input[v]);
        e.face_offsets.push_back(static_cast<std::uint32_t>(e.face_indices.size()));
    }
    e.line_offsets = input.line_offsets;
    for (const std::uint32_t v : input.line_indices)
        e.line_indices.push_back(output_of_input[v]);
    for (const std::uint32_t v : input.point_indices)
        e.points.push_back(output_of_input[v]);
    return e;
}

void append_faces(const Elements& e, Mesh& mesh) {
    for (std::size_t f = 0; f + 1 < e.face_offsets.size(); ++f) {
        mesh.add_face(std::span<const std::uint32_t>(e.face_indices)
                          .subspan(e.face_offsets[f], e.face_offsets[f + 1] - e.face_offsets[f]));
    }
}

}  // namespace

Result<EncodedRestore> encode_restore(const RestoreInput& r) {
    const Mesh& input = r.input;
    const std::span<const Vec3d> decoded_positions = r.decoded_positions;
    const std::span<const std::uint32_t> decoded_input = r.decoded_input;
    const Coincidences g = coincident_vertices(decoded_positions, input.vertex_count());
    std::vector<std::uint32_t> member_class(g.members.size());
    std::vector<std::uint32_t> class_of(input.vertex_count(), k_none);  // within a group
    for (std::size_t group = 0; group + 1 < g.starts.size(); ++group) {
        std::uint32_t classes = 0;
        for (std::uint32_t i = g.starts[group]; i < g.starts[group + 1]; ++i) {
            const std::uint32_t v = decoded_input[g.members[i]];
            if (class_of[v] == k_none)
                class_of[v] = classes++;
            member_class[i] = class_of[v];
        }
        for (std::uint32_t i = g.starts[group]; i < g.starts[group + 1]; ++i)
            class_of[decoded_input[g.members[i]]] = k_none;
    }
    EncodedRestore out;
    std::uint32_t outputs = 0;
    const std::vector<std::uint32_t> number =
        output_numbers(decoded_positions.size(), g, member_class, outputs);
    if (outputs != input.vertex_count()) {
        return make_error(ErrorCode::internal,
                          "the copies of a vertex the cut split decode to different positions");
    }
    out.output_order.assign(outputs, k_none);
    std::vector<std::uint32_t> output_of_input(input.vertex_count(), k_none);
    for (std::size_t d = 0; d < number.size(); ++d) {
        out.output_order[number[d]] = decoded_input[d];
        output_of_input[decoded_input[d]] = number[d];
    }
    out.stitched_vertices = decoded_positions.size() - outputs;

    RestoreModels models;
    SymbolWriter writer;
    (void)code_stitches(writer, models, g, member_class);
    {
        RestoreModels alone;
        SymbolWriter stitches;
        (void)code_stitches(stitches, alone, g, member_class);
        out.stitch_bytes = stitches.encoder().finish().size();
    }
    Elements elements = output_elements(input, r.loose_faces, output_of_input);
    std::uint64_t budget = std::numeric_limits<std::uint64_t>::max();
    (void)code_elements(writer, models, elements, outputs, budget);
    Mesh surface;  // over output numbers, in the input's orientation, for the cycle order
    if (!r.repeated_faces.empty() || !r.flipped_faces.empty()) {
        for (const std::uint32_t f : r.surface_faces) {
            std::vector<std::uint32_t> face;
            for (const std::uint32_t v : input.face(f))
                face.push_back(output_of_input[v]);
            surface.add_face(face);
        }
    }
    std::vector<std::uint8_t> flipped;
    if (!r.flipped_faces.empty()) {
        std::vector<std::uint8_t> is_flipped(surface.face_count(), 0);
        for (const std::uint32_t s : r.flipped_faces)
            is_flipped[s] = 1;
        for (const std::uint32_t s : cycle_order(surface, surface.face_count()))
            flipped.push_back(is_flipped[s]);
    }
    (void)code_flips(writer, models, flipped, surface.face_count(), budget);
    Repeats repeats =
        input_repeats(input, surface, r.surface_faces, r.repeated_faces, output_of_input);
    (void)code_repeats(writer, models, surface.face_count(), repeats, budget);
    const std::vector<std::uint8_t> coded = writer.encoder().finish();
    ByteWriter chunk;
    chunk.varint(coded.size());
    chunk.bytes(coded);
    if (r.coordinates == Coordinates::exact) {
        std::vector<Vec3d> exact(outputs), predicted(outputs);
        for (std::size_t d = 0; d < number.size(); ++d) {
            exact[number[d]] = input.positions[decoded_input[d]];
            predicted[number[d]] = decoded_positions[d];  // copies share it
        }
        const std::size_t before = chunk.size();
        PMC_TRY(encode_exact_positions(exact, predicted, ExactCoding::automatic, chunk));
        out.exact_bytes = chunk.size() - before;
    }
    out.bytes = std::move(chunk.data());
    return out;
}

Status apply_restore(std::span<const std::uint8_t> chunk, std::uint64_t vertices,
                     std::uint64_t faces, Coordinates coordinates, Mesh& mesh,
                     RestoredSurface* restored) {
    ByteReader reader(chunk);
    std::uint64_t coded_bytes = 0;
    if (!reader.varint(coded_bytes) || coded_bytes > reader.remaining())
        return corrupt("its coded part runs past the chunk");
    const std::size_t coded_start = chunk.size() - reader.remaining();
    const std::span<const std::uint8_t> exact_part =
        chunk.subspan(coded_start + static_cast<std::size_t>(coded_bytes));
    if (coordinates == Coordinates::quantized && !exact_part.empty())
        return corrupt("exact coordinates in a stream that says it has none");
    SymbolReader coder(chunk.subspan(coded_start, static_cast<std::size_t>(coded_bytes)));
    RestoreModels models;
    const Coincidences g = coincident_vertices(mesh.positions, vertices);
    std::vector<std::uint32_t> member_class(g.members.size());
    if (!code_stitches(coder, models, g, member_class))
        return corrupt("bad stitches");
    std::uint32_t outputs = 0;
    const std::vector<std::uint32_t> number =
        output_numbers(mesh.vertex_count(), g, member_class, outputs);
    if (outputs != vertices) {
        return corrupt("stitching leaves " + std::to_string(outputs) +
                       " vertices, the LOD table says " + std::to_string(vertices));
    }
    Elements elements;
    std::uint64_t budget = k_max_indices_per_byte * chunk.size();
    if (!code_elements(coder, models, elements, outputs, budget))
        return corrupt("bad loose faces, lines or points");
    const std::size_t surface_faces = mesh.face_count();
    std::vector<Vec3d> positions(outputs);
    for (std::size_t d = 0; d < number.size(); ++d)
        positions[number[d]] = mesh.positions[d];
    if (coordinates == Coordinates::exact) {
        Result<std::vector<Vec3d>> exact = decode_exact_positions(exact_part, positions);
        if (!exact.ok())
            return exact.error().with_context("restore LOD");
        positions = std::move(exact).value();
    }
    mesh.positions = std::move(positions);
    if (restored != nullptr)
        restored->decoded_corners = mesh.face_indices;
    for (std::uint32_t& v : mesh.face_indices)
        v = number[v];
    std::vector<std::uint8_t> flipped;
    if (!code_flips(coder, models, flipped, surface_faces, budget))
        return corrupt("bad flipped faces");
    Repeats repeats;
    if (!code_repeats(coder, models, surface_faces, repeats, budget))
        return corrupt("bad repeated faces");
    // The cycle order is sorted only when flips or repeats need it (the faces' unoriented
    // cycles do not depend on the flips).
    std::vector<std::uint32_t> order;
    if (!flipped.empty() || !repeats.count.empty())
        order = cycle_order(mesh, surface_faces);
    for (std::size_t i = 0; i < flipped.size(); ++i) {
        if (flipped[i]) {
            auto begin = mesh.face_indices.begin() + mesh.face_offsets[order[i]];
            std::reverse(begin, mesh.face_indices.begin() + mesh.face_offsets[order[i] + 1]);
            if (restored != nullptr) {
                auto corners = restored->decoded_corners.begin();
                std::reverse(corners + mesh.face_offsets[order[i]],
                             corners + mesh.face_offsets[order[i] + 1]);
            }
        }
    }
    append_faces(elements, mesh);
    append_repeats(repeats, order, mesh);
    if (mesh.face_count() != faces) {
        return corrupt(std::to_string(mesh.face_count()) + " faces, the LOD table says " +
                       std::to_string(faces));
    }
    if (restored != nullptr) {
        restored->output_of_decoded = number;
        restored->surface_faces = surface_faces;
        restored->loose_faces = elements.face_offsets.size() - 1;
    }
    mesh.line_offsets = std::move(elements.line_offsets);
    mesh.line_indices = std::move(elements.line_indices);
    mesh.point_indices = std::move(elements.points);
    return {};
}

}  // namespace pmc::codec
