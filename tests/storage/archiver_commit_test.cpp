// Archiver::commit and is_unchanged with hand-made prepared archives: the storage half of
// archiving, independent of the encoder (see archive_end_to_end_test.cpp for the whole path).
#include "pmc/storage/archiver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "entry_builders.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/stream_store.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

class ArchiverCommit : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        if (IsSkipped())
            return;
        auto catalog = Catalog::open(catalog_location());
        ASSERT_TRUE(catalog.ok()) << catalog.error().message;
        auto store = StreamStore::open(temp_path() / "streams");
        ASSERT_TRUE(store.ok());
        m_catalog.emplace(std::move(catalog).value());
        m_store.emplace(std::move(store).value());
        m_archiver.emplace(*m_catalog, *m_store);
    }

    ArchiveOutcome commit(const PreparedArchive& prepared) {
        auto outcome = m_archiver->commit(prepared);
        EXPECT_TRUE(outcome.ok()) << outcome.error().message;
        return outcome.ok() ? *outcome : ArchiveOutcome{};
    }
    CatalogEntry entry(const std::string& name) { return m_catalog->get(name)->value(); }

    std::optional<Catalog> m_catalog;
    std::optional<StreamStore> m_store;
    std::optional<Archiver> m_archiver;
};

TEST_P(ArchiverCommit, StoresTheStreamThenTheRow) {
    const std::vector<std::uint8_t> bytes = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    const ArchiveOutcome outcome =
        commit(test::prepared_stream("lion", temp_path() / "lion.off", bytes, {4, 10}));
    EXPECT_EQ(outcome.status, EntryStatus::archived);
    EXPECT_EQ(outcome.stream_bytes, 10u);
    EXPECT_EQ(outcome.draco_bytes, 99u);
    const CatalogEntry lion = entry("lion");
    EXPECT_EQ(lion.status, EntryStatus::archived);
    EXPECT_EQ(lion.source_path, (temp_path() / "lion.off").string());
    EXPECT_EQ(lion.degree_histogram, "3:4");
    EXPECT_EQ(
        lion.encoder_options,
        "bits=12 cp=1 curv=1 lift=1 aq=0 positions=quantized attribute-bits=12 normal-bits=10");
    ASSERT_EQ(lion.lods.size(), 2u);
    EXPECT_EQ(lion.lods[0], (LodRow{0, 4, 4, 4, std::nullopt}));
    EXPECT_EQ(*m_store->read_prefix(lion.stream->location, 10), bytes);
}

// The whole path from a source file: what the reader reports as not kept reaches the outcome
// (pmc add's warning, pmcd's log line) and the catalog entry.
TEST_P(ArchiverCommit, WhatTheSourceHoldsButTheStreamDoesNotReachesOutcomeAndCatalog) {
    std::string text = io::format_mesh(io::synthetic::tetrahedron(), io::MeshFormat::obj);
    text += "vn 0 0 1\nusemtl red\n";
    const auto source = temp_dir().write_file("cup.obj", text);
    ArchiveRequest request;
    request.source = source;
    request.name = "cup";
    request.draco_baseline = false;
    const PreparedArchive prepared = prepare_archive(request);
    ASSERT_FALSE(prepared.failed()) << prepared.error->message;
    const std::vector<std::string> expected = {"OBJ normals (vn, 1 line)",
                                               "OBJ material assignments (usemtl, 1 line)"};
    EXPECT_EQ(prepared.not_kept, expected);
    const ArchiveOutcome outcome = commit(prepared);
    EXPECT_EQ(outcome.status, EntryStatus::archived);
    EXPECT_EQ(outcome.not_kept, expected);
    EXPECT_EQ(entry("cup").not_kept, expected);
}

// A source that is not a 2-manifold, archived with exact positions: the catalog says so, and
// its whole stream gives back the source's own numbers.
TEST_P(ArchiverCommit, ExactPositionsOfANonManifoldSourceAreRecordedAndRestored) {
    const auto source =
        temp_dir().write_file("fins.off",
                              "OFF\n5 3 0\n0.1 0 0\n1 0.2 0\n0 1 0.3\n0 -1 0.7\n0 0.01 1\n"
                              "3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    ArchiveRequest request;
    request.source = source;
    request.name = "fins";
    request.draco_baseline = false;
    request.options.exact_positions = true;
    const PreparedArchive prepared = prepare_archive(request);
    ASSERT_FALSE(prepared.failed()) << prepared.error->message;
    EXPECT_EQ(commit(prepared).status, EntryStatus::archived);
    const CatalogEntry fins = entry("fins");
    EXPECT_EQ(fins.encoder_options,
              "bits=12 cp=1 curv=1 lift=1 aq=0 positions=exact attribute-bits=12 normal-bits=10");
    auto bytes = m_store->read_prefix(fins.stream->location, fins.stream->bytes);
    ASSERT_TRUE(bytes.ok());
    auto decoded = codec::decode(*bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    auto original = io::read_mesh_file(source);
    ASSERT_TRUE(original.ok());
    std::vector<Vec3d> want = original->positions, got = decoded->mesh.positions;
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
    EXPECT_EQ(decoded->mesh.face_count(), 3u);
}

TEST_P(ArchiverCommit, ReArchiveReplacesAndRemovesTheOldStream) {
    commit(test::prepared_stream("lion", temp_path() / "lion.off", {1, 2, 3}, {3}));
    const std::string old_location = entry("lion").stream->location;
    commit(test::prepared_stream("lion", temp_path() / "lion.off", {4, 5, 6, 7}, {2, 4}));
    const CatalogEntry lion = entry("lion");
    EXPECT_NE(lion.stream->location, old_location);
    EXPECT_FALSE(m_store->contains(old_location));
    EXPECT_EQ(*m_store->locations(), std::vector<std::string>{lion.stream->location});
}

TEST_P(ArchiverCommit, SharedStreamSurvivesItsFirstOwnerMoving) {
    commit(test::prepared_stream("a", temp_path() / "a.off", {1, 2, 3}, {3}));
    const ArchiveOutcome b =
        commit(test::prepared_stream("b", temp_path() / "b.off", {1, 2, 3}, {3}));
    EXPECT_TRUE(b.unchanged_stream);
    const std::string shared = entry("a").stream->location;
    commit(test::prepared_stream("a", temp_path() / "a.off", {9, 9}, {2}));
    EXPECT_TRUE(m_store->contains(shared));  // b still points at it
}

TEST_P(ArchiverCommit, FailedReArchiveKeepsTheOldGoodStream) {
    commit(test::prepared_stream("lion", temp_path() / "lion.off", {1, 2, 3}, {3}));
    const std::string good = entry("lion").stream->location;
    const ArchiveOutcome outcome = commit(
        test::prepared_failure("lion", temp_path() / "lion.off", "lion.off: line 3: bad face"));
    EXPECT_EQ(outcome.status, EntryStatus::failed);
    EXPECT_TRUE(outcome.kept_previous_stream);
    const CatalogEntry lion = entry("lion");
    EXPECT_EQ(lion.status, EntryStatus::failed);
    EXPECT_EQ(lion.error, "lion.off: line 3: bad face");
    EXPECT_EQ(lion.stream->location, good);
    EXPECT_TRUE(m_store->contains(good));
}

TEST_P(ArchiverCommit, FailureOfANewSourceIsRecordedWithoutStream) {
    const ArchiveOutcome outcome =
        commit(test::prepared_failure("bad", temp_path() / "bad.obj", "bad.obj: not manifold"));
    EXPECT_FALSE(outcome.kept_previous_stream);
    EXPECT_EQ(entry("bad").status, EntryStatus::failed);
    EXPECT_FALSE(entry("bad").has_stream());
}

// A real stream, so that it carries this build's format tag.
std::vector<std::uint8_t> current_stream() {
    auto encoded = codec::encode(io::synthetic::tetrahedron(), {});
    EXPECT_TRUE(encoded.ok());
    return encoded.ok() ? encoded->bytes : std::vector<std::uint8_t>{};
}

TEST_P(ArchiverCommit, UnchangedMeansSameSizeMtimeAndHash) {
    const auto source = temp_dir().write_file("cube.off", "OFF\n0 0 0\n");
    const std::vector<std::uint8_t> stream = current_stream();
    PreparedArchive prepared = test::prepared_stream("cube", source, stream, {stream.size()});
    prepared.stamp = *stamp_file(source);
    EXPECT_FALSE(*m_archiver->is_unchanged(source, "cube"));
    commit(prepared);
    EXPECT_TRUE(*m_archiver->is_unchanged(source, "cube"));
    EXPECT_FALSE(*m_archiver->is_unchanged(source, "other-name"));
    // Same size, new bytes and mtime.
    temp_dir().write_file("cube.off", "OFF\n1 0 0\n");
    EXPECT_FALSE(*m_archiver->is_unchanged(source, "cube"));
}

TEST_P(ArchiverCommit, AStreamThisBuildCannotReadIsNotUnchanged) {
    // The source is the same, but its stream was written in a format version this build does
    // not decode (by a newer pmc, or before the first stable version), or is gone from the
    // store: archiving it again is what repairs it.
    const auto source = temp_dir().write_file("cube.off", "OFF\n0 0 0\n");
    std::vector<std::uint8_t> stream = current_stream();
    ASSERT_GE(stream.size(), codec::k_format_tag_bytes);
    ASSERT_TRUE(codec::is_current_format(stream));
    stream[4] ^= 0x40;  // the version's low byte
    ASSERT_FALSE(codec::is_decodable_format(stream));
    PreparedArchive prepared = test::prepared_stream("cube", source, stream, {stream.size()});
    prepared.stamp = *stamp_file(source);
    commit(prepared);
    EXPECT_FALSE(*m_archiver->is_unchanged(source, "cube"));

    prepared = test::prepared_stream("cube", source, current_stream(), {stream.size()});
    prepared.stamp = *stamp_file(source);
    commit(prepared);
    EXPECT_TRUE(*m_archiver->is_unchanged(source, "cube"));
    ASSERT_TRUE(m_store->remove(entry("cube").stream->location).ok());
    EXPECT_FALSE(*m_archiver->is_unchanged(source, "cube"));
}

TEST(ArchiveName, IsThePathBelowTheRootWithoutExtension) {
    EXPECT_EQ(archive_name("/archive/statues/lion.obj", "/archive").value(), "statues/lion");
    EXPECT_EQ(archive_name("/archive/statues/lion.obj", "/archive/").value(), "statues/lion");
    EXPECT_EQ(archive_name("/archive/lion.ply", "/archive").value(), "lion");
    EXPECT_EQ(archive_name("/archive/statues/lion.obj", "").value(), "lion");
}

// `pmc add --root R` used to name a file outside R by its stem without a word.
TEST(ArchiveName, AFileOutsideTheRootIsAnErrorThatSaysSo) {
    const Result<std::string> name = archive_name("/elsewhere/lion.ply", "/archive");
    ASSERT_FALSE(name.ok());
    EXPECT_EQ(name.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(name.error().message.find("is not below the root '/archive'"), std::string::npos)
        << name.error().message;
    EXPECT_FALSE(archive_name("/archive/../elsewhere/lion.ply", "/archive").ok());
}

// "...obj" has the stem "..", "sub/..obj" the name "sub/."; a newline in a file name forged log
// lines and broke pmc list's table. Such names are refused, with a message naming the file.
TEST(ArchiveName, DotComponentsAndControlCharactersAreRefused) {
    for (const char* source :
         {"/archive/...obj", "/archive/sub/..obj", "/archive/a\nb.obj", "/archive/tab\there.off",
          "/archive/bad\xff.ply", "/archive/esc\x1b[31m.obj"}) {
        const Result<std::string> name = archive_name(source, "/archive");
        ASSERT_FALSE(name.ok()) << source;
        EXPECT_EQ(name.error().code, ErrorCode::invalid_argument);
        EXPECT_NE(name.error().message.find(source), std::string::npos) << name.error().message;
    }
    EXPECT_EQ(archive_name("/archive/caf\xc3\xa9 \xe2\x82\xac.obj", "/archive").value(),
              "caf\xc3\xa9 \xe2\x82\xac");
    EXPECT_FALSE(check_archive_name("a//b").ok());
    EXPECT_FALSE(check_archive_name("a/").ok());
    EXPECT_FALSE(check_archive_name("").ok());
    EXPECT_TRUE(check_archive_name("statues/lion").ok());
}

INSTANTIATE_TEST_SUITE_P(Backends, ArchiverCommit, PMC_CATALOG_BACKENDS);

}  // namespace
}  // namespace pmc::storage
