// The decoder treats every stream as hostile (streams of meshes that are not surfaces
// included: their restore LOD, restore_chunk.hpp). Every prefix of a stream decodes to the finest
// LOD it holds completely (or fails as truncated before the base mesh); randomly corrupted
// copies fail with an error or decode to a valid mesh; and corruption that a forger hides from
// the checksums (chunk CRCs recomputed) still never crashes, hangs or yields an invalid mesh.
// Each decode gets its own exactly-sized allocation so the sanitizers see every overread.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "format.hpp"
#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

std::vector<std::vector<std::uint8_t>> sample_streams() {
    std::vector<Mesh> meshes = {io::synthetic::tetrahedron(), io::synthetic::quad_torus(8, 6),
                                io::synthetic::grid_with_holes(8, 2),
                                io::synthetic::mixed_degree_surface(6),
                                io::synthetic::several_components(),
                                // its coarse chunks remove chord vertices (format 13)
                                io::synthetic::split_edges(io::synthetic::quad_grid(60, 40))};
    for (const char* odd : {"mobius_strip_9", "joined_tetrahedra", "duplicate_faces",
                            "points_and_lines", "degenerate_faces"}) {
        for (const io::synthetic::NamedMesh& m : io::synthetic::odd_meshes()) {
            if (m.name == odd)
                meshes.push_back(m.mesh);
        }
    }
    std::vector<std::vector<std::uint8_t>> streams;
    std::uint64_t chord_vertices = 0;
    for (const Mesh& m : meshes) {
        auto e = encode(m);
        EXPECT_TRUE(e.ok()) << e.error().message;
        if (e.ok()) {
            streams.push_back(e->bytes);
            chord_vertices += e->stats.chord_vertices;
        }
    }
    EXPECT_GT(chord_vertices, 0u) << "no sample stream has chord symbols";
    // Attribute sections (format.hpp): each kind, progressive and last-LOD-only, quantized and
    // exact.
    EncodeOptions exact_attributes;
    exact_attributes.exact_attributes = true;
    for (const io::synthetic::NamedMesh& m : io::synthetic::attribute_meshes()) {
        const bool exact_kind = m.name == "uv_seams";
        if (m.name != "everything" && m.name != "flat_normals" && !exact_kind)
            continue;
        auto e = encode(m.mesh, exact_kind ? exact_attributes : EncodeOptions{});
        EXPECT_TRUE(e.ok()) << e.error().message;
        if (e.ok())
            streams.push_back(e->bytes);
    }
    EncodeOptions exact;
    exact.exact_positions = true;
    for (const Mesh& m : {io::synthetic::quad_torus(5, 4), meshes.back()}) {
        auto e = encode(m, exact);
        EXPECT_TRUE(e.ok()) << e.error().message;
        if (e.ok())
            streams.push_back(e->bytes);
    }
    return streams;
}

// PMC_FUZZ_TRIALS raises the number of corrupted copies per stream for longer local runs.
int trials(int default_count) {
    const char* env = std::getenv("PMC_FUZZ_TRIALS");
    return env ? std::max(1, std::atoi(env)) : default_count;
}

std::uint64_t next_random(std::uint64_t& state) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 17;
}

// The chunks of a stream, the base mesh first.
std::vector<std::vector<std::uint8_t>> split_chunks(const std::vector<std::uint8_t>& stream,
                                                    const Header& h) {
    std::vector<std::vector<std::uint8_t>> chunks;
    for (const ChunkEntry& c : h.chunks) {
        const auto begin = stream.begin() + static_cast<std::ptrdiff_t>(c.chunk_offset);
        chunks.emplace_back(begin, begin + static_cast<std::ptrdiff_t>(c.bytes));
    }
    return chunks;
}

// A stream from a (possibly forged) header and chunks, the header and the records written anew
// so that their checksums hold.
std::vector<std::uint8_t> reassemble(Header h,
                                     const std::vector<std::vector<std::uint8_t>>& chunks) {
    std::vector<std::uint8_t> bytes = write_header(h);
    for (std::size_t k = 0; k < chunks.size(); ++k)
        append_record(bytes, h.flags, h.chunks[k], k == 0 ? nullptr : &h.chunks[k - 1], chunks[k]);
    return bytes;
}

// A decode result must be an error, or a mesh that is valid and matches the LOD table.
void expect_safe(const std::vector<std::uint8_t>& bytes) {
    const std::vector<std::uint8_t> exact(bytes.begin(), bytes.end());
    auto d = decode(exact);
    if (!d.ok())
        return;
    ASSERT_LT(d->lod, d->info.lods.size());
    EXPECT_EQ(d->mesh.vertex_count(), d->info.lods[d->lod].vertices);
    EXPECT_EQ(d->mesh.face_count(), d->info.lods[d->lod].faces);
    EXPECT_TRUE(check_mesh_elements(d->mesh).ok());  // attributes included
    if (!d->info.lods[d->lod].restores_input)
        EXPECT_TRUE(test::is_valid_manifold(d->mesh));
}

TEST(HostileStream, EveryPrefixDecodesToTheLastCompleteLod) {
    for (const auto& stream : sample_streams()) {
        auto info = inspect(stream);
        ASSERT_TRUE(info.ok());
        for (std::size_t n = 0; n <= stream.size(); ++n) {
            const std::vector<std::uint8_t> prefix(stream.begin(), stream.begin() + n);
            auto d = decode(prefix);
            std::size_t expected = 0;
            bool any = false;
            for (std::size_t k = 0; k < info->lods.size(); ++k) {
                if (info->lods[k].byte_end <= n) {
                    expected = k;
                    any = true;
                }
            }
            if (!any) {
                ASSERT_FALSE(d.ok()) << "prefix " << n;
                EXPECT_EQ(d.error().code, ErrorCode::truncated_stream) << d.error().message;
                continue;
            }
            ASSERT_TRUE(d.ok()) << "prefix " << n << ": " << d.error().message;
            EXPECT_EQ(d->lod, expected) << "prefix " << n;
            EXPECT_EQ(d->complete, expected + 1 == info->lods.size());
        }
    }
}

TEST(HostileStream, RandomCorruptionIsAnErrorOrAValidMesh) {
    std::uint64_t seed = 2024;
    for (const auto& stream : sample_streams()) {
        for (int trial = 0; trial < trials(600); ++trial) {
            std::vector<std::uint8_t> bad = stream;
            const int edits = 1 + static_cast<int>(next_random(seed) % 4);
            for (int e = 0; e < edits; ++e) {
                const std::size_t at = next_random(seed) % bad.size();
                if (next_random(seed) % 2) {
                    bad[at] ^= static_cast<std::uint8_t>(1u << (next_random(seed) % 8));
                } else {
                    bad[at] = static_cast<std::uint8_t>(next_random(seed));
                }
            }
            if (next_random(seed) % 4 == 0)
                bad.resize(next_random(seed) % (bad.size() + 1));
            expect_safe(bad);
        }
    }
}

// Rewrites chunk bytes at random and then fixes the chunk checksums, so the decoder's own
// validation is all that stands between the forged chunk and memory.
TEST(HostileStream, ForgedChunksWithValidChecksumsAreSafe) {
    std::uint64_t seed = 77;
    for (const auto& stream : sample_streams()) {
        auto header = read_header(stream);
        ASSERT_TRUE(header.ok());
        for (int trial = 0; trial < trials(800); ++trial) {
            Header h = *header;
            std::vector<std::vector<std::uint8_t>> chunks = split_chunks(stream, h);
            const std::size_t victim = next_random(seed) % chunks.size();
            auto& chunk = chunks[victim];
            const int edits = 1 + static_cast<int>(next_random(seed) % 6);
            for (int e = 0; e < edits && !chunk.empty(); ++e) {
                chunk[next_random(seed) % chunk.size()] =
                    static_cast<std::uint8_t>(next_random(seed));
            }
            if (next_random(seed) % 5 == 0 && chunk.size() > 1)
                chunk.resize(chunk.size() / 2);
            expect_safe(reassemble(h, chunks));
        }
    }
}

// Rewrites LOD entries (counts, flags, attribute bytes, stored distances) and recomputes the
// records' checksums: the entries' own checks and the decoder's must catch every lie.
TEST(HostileStream, ForgedEntriesWithValidChecksumsAreSafe) {
    std::uint64_t seed = 31;
    for (const auto& stream : sample_streams()) {
        auto header = read_header(stream);
        ASSERT_TRUE(header.ok());
        const auto chunks = split_chunks(stream, *header);
        for (int trial = 0; trial < trials(400); ++trial) {
            Header h = *header;
            ChunkEntry& e = h.chunks[next_random(seed) % h.chunks.size()];
            const std::uint64_t amount = next_random(seed) % 5;
            switch (next_random(seed) % 5) {
                case 0:
                    e.vertices = next_random(seed) % 2 ? e.vertices + amount
                                                       : e.vertices - std::min(e.vertices, amount);
                    break;
                case 1:
                    e.faces = next_random(seed) % 2 ? e.faces + amount
                                                    : e.faces - std::min(e.faces, amount);
                    break;
                case 2:  // any flag this version knows but k_lod_sections (see below)
                    e.flags = static_cast<std::uint8_t>(next_random(seed) % 16);
                    break;
                case 3:
                    e.attribute_bytes = next_random(seed) % (e.bytes + 2);
                    break;
                default:
                    if (e.distortion)
                        e.distortion->rms = INFINITY;
                    break;
            }
            expect_safe(reassemble(h, chunks));
        }
    }
}

// k_lod_unlifted (format 11) says a decimation step of a lifted stream was left unlifted: on
// LOD 0, a restore or refinement LOD, or in a stream without lifting it is refused.
TEST(HostileStream, UnliftedFlagsOutsideALiftedDecimationLodAreRefused) {
    auto refused = [](const std::vector<std::uint8_t>& stream, std::size_t k) {
        auto header = read_header(stream);
        ASSERT_TRUE(header.ok()) << header.error().message;
        ASSERT_LT(k, header->chunks.size());
        Header h = *header;
        h.chunks[k].flags |= k_lod_unlifted;
        const auto forged = read_header(reassemble(h, split_chunks(stream, *header)));
        ASSERT_FALSE(forged.ok()) << "LOD " << k;
        EXPECT_NE(forged.error().message.find("unlifted"), std::string::npos)
            << forged.error().message;
    };
    const Mesh sphere = io::synthetic::bumpy_sphere(3, 5);
    auto lifted = encode(sphere);
    ASSERT_TRUE(lifted.ok());
    refused(lifted->bytes, 0);
    EncodeOptions no_lifting;
    no_lifting.lifting = false;
    auto plain = encode(sphere, no_lifting);
    ASSERT_TRUE(plain.ok());
    refused(plain->bytes, 1);
    EncodeOptions exact;
    exact.exact_positions = true;
    auto restore = encode(sphere, exact);
    ASSERT_TRUE(restore.ok());
    refused(restore->bytes, restore->info.lods.size() - 1);
    EncodeOptions adaptive;
    adaptive.adaptive_quantization = true;
    auto refined = encode(sphere, adaptive);
    ASSERT_TRUE(refined.ok());
    std::size_t refinement = 0;
    for (std::size_t k = 0; k < refined->info.lods.size(); ++k)
        refinement = refined->info.lods[k].refinement ? k : refinement;
    ASSERT_GT(refinement, 0u);
    refused(refined->bytes, refinement);
    // A lifted stream's decimation LOD may carry it either way: the mesh is valid both ways.
    auto header = read_header(lifted->bytes);
    ASSERT_TRUE(header.ok());
    for (std::size_t k = 1; k < header->chunks.size(); ++k) {
        Header h = *header;
        h.chunks[k].flags ^= k_lod_unlifted;
        expect_safe(reassemble(h, split_chunks(lifted->bytes, *header)));
    }
}

// A forged header that announces fewer refinement LODs (adaptive quantization) than the
// entries hold: each refinement adds a bit of precision from the header's count on, so a
// prefix holding one too many must be refused, not decoded past the grid's bits (UBSan once
// caught a negative shift there, on a fuzzed input).
TEST(HostileStream, MoreRefinementLodsThanTheHeaderSaysAreRefused) {
    EncodeOptions options;
    options.adaptive_quantization = true;
    const auto encoded = encode(io::synthetic::bumpy_sphere(3, 6), options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    auto header = read_header(encoded->bytes);
    ASSERT_TRUE(header.ok());
    ASSERT_GT(header->refinements, 0u) << "the sphere should take refinement LODs";
    Header h = *header;
    h.refinements -= 1;
    const std::vector<std::uint8_t> forged = reassemble(h, split_chunks(encoded->bytes, *header));
    std::size_t last_refinement = 0;
    for (std::size_t k = 0; k < h.chunks.size(); ++k) {
        if ((h.chunks[k].flags & k_lod_refinement) != 0)
            last_refinement = k;
    }
    const auto forged_header = read_header(forged);
    ASSERT_FALSE(forged_header.ok());
    EXPECT_EQ(forged_header.error().code, ErrorCode::corrupt_stream);
    const std::uint64_t end = h.chunks[last_refinement].end;
    const auto prefix = decode(std::span(forged).first(end));
    ASSERT_FALSE(prefix.ok());
    EXPECT_NE(prefix.error().message.find("refinement"), std::string::npos)
        << prefix.error().message;
    for (std::size_t n = 0; n <= forged.size(); n += 7)
        expect_safe(std::vector<std::uint8_t>(forged.begin(), forged.begin() + n));
}

// Forged attribute descriptions (with valid checksums): labels taken away, codings, bits and
// ranges changed, rows declared missing; the decoder must refuse them or give valid attributes.
TEST(HostileStream, ForgedAttributeDescriptionsAreSafe) {
    std::uint64_t seed = 99;
    std::size_t with_attributes = 0;
    for (const auto& stream : sample_streams()) {
        auto header = read_header(stream);
        ASSERT_TRUE(header.ok());
        if (header->attributes.empty())
            continue;
        ++with_attributes;
        for (int trial = 0; trial < trials(200); ++trial) {
            Header h = *header;
            AttributePlan& p = h.attributes[next_random(seed) % h.attributes.size()];
            switch (next_random(seed) % 7) {
                case 0:
                    p.labels.clear();
                    break;
                case 1:
                    p.info.coding = static_cast<AttributeCoding>(next_random(seed) % 4);
                    p.min.assign(p.info.components, 0);
                    p.step.assign(p.info.components, 1);
                    break;
                case 2:
                    p.info.bits = static_cast<int>(next_random(seed) % 30);
                    break;
                case 3:
                    p.presence = !p.presence;
                    break;
                case 4:
                    p.info.progressive = !p.info.progressive;
                    break;
                case 5:  // a grid whose far end is beyond a float (found by the fuzzer)
                    if (p.info.coding == AttributeCoding::quantized) {
                        p.min.assign(p.info.components, 3.0e38);
                        p.step.assign(p.info.components, 1e36);
                    }
                    break;
                default:
                    p.info.type = static_cast<ScalarType>(next_random(seed) % 8);
                    break;
            }
            expect_safe(reassemble(h, split_chunks(stream, *header)));
        }
    }
    EXPECT_GT(with_attributes, 0u);
}

TEST(HostileStream, AQuantizedRangeBeyondItsTypeIsRefused) {
    // The fuzzer's finding: an f32 attribute's grid forged to end past the largest float decoded
    // to infinite texture coordinates.
    std::size_t forged = 0;
    for (const auto& stream : sample_streams()) {
        auto header = read_header(stream);
        ASSERT_TRUE(header.ok());
        for (std::size_t a = 0; a < header->attributes.size(); ++a) {
            if (header->attributes[a].info.coding != AttributeCoding::quantized)
                continue;
            Header h = *header;
            AttributePlan& p = h.attributes[a];
            p.step.assign(p.info.components, p.info.type == ScalarType::f32 ? 1e36 : 1e305);
            const auto d = decode(reassemble(h, split_chunks(stream, *header)));
            ASSERT_FALSE(d.ok()) << p.info.name;
            EXPECT_EQ(d.error().code, ErrorCode::corrupt_stream);
            EXPECT_NE(d.error().message.find("range beyond its type"), std::string::npos)
                << d.error().message;
            ++forged;
        }
    }
    EXPECT_GT(forged, 0u);
}

TEST(HostileStream, ForgedHeadersAreRejectedBeforeAllocating) {
    const auto stream = sample_streams().front();
    auto header = read_header(stream);
    ASSERT_TRUE(header.ok());
    Header h = *header;
    h.chunks.back().vertices = h.vertices = 1ull << 40;  // absurd counts
    auto d = decode(reassemble(h, split_chunks(stream, *header)));
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().code, ErrorCode::limit_exceeded);

    std::vector<std::uint8_t> wrong_version = stream;
    wrong_version[4] = 99;
    auto v = decode(wrong_version);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().code, ErrorCode::unsupported_version);

    std::vector<std::uint8_t> not_pmc = {'n', 'o', 't', ' ', 'a', ' ', 'm', 'e', 's', 'h'};
    auto n = decode(not_pmc);
    ASSERT_FALSE(n.ok());
    EXPECT_EQ(n.error().code, ErrorCode::corrupt_stream);
}

// Counts inside the decoder's limits but far beyond what the stream's bytes could carry: the
// decoder sizes its mesh from the LOD table, capped in proportion to the bytes present, so the
// claim costs no large allocation (under ASan an uncapped 2^30-vertex reservation would abort)
// and the mismatch is reported when the chunk is decoded.
TEST(HostileStream, ClaimedCountsBeyondTheBytesCostNoAllocation) {
    const auto stream = sample_streams()[1];
    auto header = read_header(stream);
    ASSERT_TRUE(header.ok());
    Header h = *header;
    h.chunks.back().vertices = h.vertices = 1ull << 30;
    h.chunks.back().faces = h.faces = 1ull << 30;
    auto d = decode(reassemble(h, split_chunks(stream, *header)));
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().code, ErrorCode::corrupt_stream) << d.error().message;
}

}  // namespace
}  // namespace pmc::codec
