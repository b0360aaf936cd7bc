#include "pmc/storage/catalog.hpp"

#include <algorithm>
#include <charconv>
#include <ctime>
#include <limits>

#include "name_match.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/printable.hpp"
#include "pmc/storage/schema.hpp"
#include "pmc/storage/statement.hpp"

namespace pmc::storage {

namespace {

// The entry columns in the order read_entry() expects.
constexpr std::string_view k_entry_columns =
    "id, name, source_path, source_size, source_mtime_ns, content_hash, input_format, vertices, "
    "faces, degree_histogram, encoder_options, status, error, stream_location, stream_bytes, "
    "draco_bytes, draco_encode_seconds, draco_decode_seconds, encode_seconds, total_seconds, "
    "updated_at, stream_source_size, not_kept";

// The assignable columns (all but id), bound as ?1..?22 by bind_entry().
constexpr std::string_view k_assign_columns =
    "name = ?1, source_path = ?2, source_size = ?3, source_mtime_ns = ?4, content_hash = ?5, "
    "input_format = ?6, vertices = ?7, faces = ?8, degree_histogram = ?9, encoder_options = ?10, "
    "status = ?11, error = ?12, stream_location = ?13, stream_bytes = ?14, draco_bytes = ?15, "
    "draco_encode_seconds = ?16, draco_decode_seconds = ?17, encode_seconds = ?18, "
    "total_seconds = ?19, updated_at = ?20, stream_source_size = ?21, not_kept = ?22";

// not_kept items are stored one per line (they hold no newline: CatalogEntry::not_kept).
std::vector<std::string> split_lines(std::string_view text) {
    std::vector<std::string> items;
    while (!text.empty()) {
        const std::size_t end = std::min(text.find('\n'), text.size());
        items.emplace_back(text.substr(0, end));
        text.remove_prefix(std::min(end + 1, text.size()));
    }
    return items;
}

std::int64_t now_seconds() {
    return static_cast<std::int64_t>(std::time(nullptr));
}

Result<CatalogEntry> read_entry(const Statement& row) {
    CatalogEntry entry;
    entry.id = row.column_int(0);
    entry.name = row.column_text(1);
    entry.source_path = row.column_text(2);
    entry.stamp.size = row.column_uint(3);
    entry.stamp.mtime_ns = row.column_int(4);
    PMC_TRY_ASSIGN(entry.stamp.content_hash, hash_from_hex(row.column_text(5)));
    entry.input_format = row.column_text(6);
    entry.vertices = row.column_uint(7);
    entry.faces = row.column_uint(8);
    entry.degree_histogram = row.column_text(9);
    entry.encoder_options = row.column_text(10);
    PMC_TRY_ASSIGN(entry.status, status_from_name(row.column_text(11)));
    entry.error = row.column_text(12);
    if (auto location = row.column_optional_text(13)) {
        // Rows from schema version 1 have no stream source size: the stamp's is the best guess.
        entry.stream = StreamRef{std::move(*location), row.column_uint(14),
                                 row.column_optional_uint(21).value_or(entry.stamp.size)};
    }
    entry.draco_bytes = row.column_optional_uint(15);
    entry.draco_encode_seconds = row.column_optional_double(16);
    entry.draco_decode_seconds = row.column_optional_double(17);
    entry.encode_seconds = row.column_double(18);
    entry.total_seconds = row.column_double(19);
    entry.updated_at = row.column_int(20);
    entry.not_kept = split_lines(row.column_text(22));
    return entry;
}

void bind_entry(Statement& statement, const CatalogEntry& entry, std::int64_t updated_at) {
    statement.bind(1, entry.name)
        .bind(2, entry.source_path)
        .bind(3, entry.stamp.size)
        .bind(4, entry.stamp.mtime_ns)
        .bind(5, hash_to_hex(entry.stamp.content_hash))
        .bind(6, entry.input_format)
        .bind(7, entry.vertices)
        .bind(8, entry.faces)
        .bind(9, entry.degree_histogram)
        .bind(10, entry.encoder_options)
        .bind(11, status_name(entry.status))
        .bind(12, entry.error);
    if (entry.stream) {
        statement.bind(13, entry.stream->location).bind(14, entry.stream->bytes);
    } else {
        statement.bind_null(13).bind_null(14);
    }
    statement.bind(15, entry.draco_bytes)
        .bind(16, entry.draco_encode_seconds)
        .bind(17, entry.draco_decode_seconds)
        .bind(18, entry.encode_seconds)
        .bind(19, entry.total_seconds)
        .bind(20, updated_at);
    if (entry.stream) {
        statement.bind(21, entry.stream->source_bytes);
    } else {
        statement.bind_null(21);
    }
    statement.bind(22, io::not_kept_text(entry.not_kept, "\n"));
}

// The invariants the catalog promises its readers: an archived entry has a stream and a LOD
// table indexed 0..n-1 with strictly increasing byte ends, the last one the stream's size.
Status check_entry(const CatalogEntry& entry) {
    auto invalid = [&](const std::string& problem) {
        return make_error(ErrorCode::invalid_argument,
                          "catalog entry \"" + entry.name + "\": " + problem);
    };
    PMC_TRY(check_archive_name(entry.name));
    if (entry.status == EntryStatus::archived && !entry.stream) {
        return invalid("archived without a stream");
    }
    if (entry.stream.has_value() == entry.lods.empty()) {
        return invalid(entry.stream ? "stream without LOD table" : "LOD table without stream");
    }
    for (std::size_t i = 0; i < entry.lods.size(); ++i) {
        const LodRow& lod = entry.lods[i];
        if (lod.index != i || lod.byte_end == 0 ||
            (i > 0 && lod.byte_end <= entry.lods[i - 1].byte_end)) {
            return invalid("LOD " + std::to_string(i) + " out of order");
        }
    }
    if (entry.stream && entry.lods.back().byte_end != entry.stream->bytes) {
        return invalid("last LOD ends at " + std::to_string(entry.lods.back().byte_end) +
                       ", the stream holds " + std::to_string(entry.stream->bytes) + " bytes");
    }
    return {};
}

struct ExistingRow {
    std::int64_t id = 0;
    std::optional<std::string> location;
};

Result<std::optional<ExistingRow>> find_existing(Database& db, std::string_view name) {
    PMC_TRY_ASSIGN(Statement select,
                   db.prepare("SELECT id, stream_location FROM meshes WHERE name = ?1"));
    select.bind(1, name);
    PMC_TRY_ASSIGN(const bool found, select.step());
    if (!found) {
        return std::optional<ExistingRow>{};
    }
    return std::optional<ExistingRow>{
        ExistingRow{select.column_int(0), select.column_optional_text(1)}};
}

Status insert_lods(Database& db, std::int64_t mesh_id, const std::vector<LodRow>& lods) {
    PMC_TRY_ASSIGN(Statement clear, db.prepare("DELETE FROM lods WHERE mesh_id = ?1"));
    clear.bind(1, mesh_id);
    PMC_TRY(clear.run());
    PMC_TRY_ASSIGN(Statement insert,
                   db.prepare("INSERT INTO lods (mesh_id, lod_index, byte_end, vertices, faces, "
                              "rms, hausdorff) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
    for (const LodRow& lod : lods) {
        insert.reset();
        insert.bind(1, mesh_id).bind(2, lod.index).bind(3, lod.byte_end).bind(4, lod.vertices);
        insert.bind(5, lod.faces);
        if (lod.distortion) {
            insert.bind(6, lod.distortion->rms).bind(7, lod.distortion->hausdorff);
        } else {
            insert.bind_null(6).bind_null(7);
        }
        PMC_TRY(insert.run());
    }
    return {};
}

constexpr const char* k_lod_columns = "lod_index, byte_end, vertices, faces, rms, hausdorff";

LodRow read_lod_row(const Statement& select) {
    LodRow row{static_cast<std::uint32_t>(select.column_int(0)), select.column_uint(1),
               select.column_uint(2), select.column_uint(3), std::nullopt};
    if (!select.is_null(4) && !select.is_null(5))
        row.distortion = codec::SurfaceDistance{select.column_double(4), select.column_double(5)};
    return row;
}

}  // namespace

Status check_archive_name(std::string_view name) {
    const auto refuse = [&](const std::string& problem) {
        return make_error(ErrorCode::invalid_argument,
                          "the name " + io::quoted(name) + " " + problem);
    };
    if (name.empty())
        return refuse("is empty");
    if (io::has_control_characters(name))
        return refuse("holds a control character or invalid UTF-8");
    for (std::size_t start = 0; start <= name.size();) {
        const std::size_t end = std::min(name.find('/', start), name.size());
        const std::string_view component = name.substr(start, end - start);
        if (component.empty() || component == "." || component == "..") {
            return refuse("has an empty, '.' or '..' component");
        }
        start = end + 1;
    }
    return {};
}

const char* status_name(EntryStatus status) {
    switch (status) {
        case EntryStatus::archived:
            return "archived";
        case EntryStatus::failed:
            return "failed";
    }
    return "?";
}

Result<EntryStatus> status_from_name(std::string_view name) {
    if (name == "archived") {
        return EntryStatus::archived;
    }
    if (name == "failed") {
        return EntryStatus::failed;
    }
    return make_error(ErrorCode::corrupt_stream,
                      "unknown entry status \"" + std::string(name) + "\"");
}

std::string format_degree_histogram(const std::vector<std::uint64_t>& histogram) {
    std::string text;
    for (std::size_t degree = 0; degree < histogram.size(); ++degree) {
        if (histogram[degree] == 0) {
            continue;
        }
        if (!text.empty()) {
            text += ';';
        }
        text += std::to_string(degree) + ':' + std::to_string(histogram[degree]);
    }
    return text;
}

Result<std::vector<std::uint64_t>> parse_degree_histogram(std::string_view text) {
    std::vector<std::uint64_t> histogram;
    auto invalid = [&] {
        return make_error(ErrorCode::invalid_argument,
                          "degree histogram \"" + std::string(text) + "\" is not \"d:n;d:n\"");
    };
    while (!text.empty()) {
        const std::size_t end = std::min(text.find(';'), text.size());
        const std::string_view item = text.substr(0, end);
        const std::size_t colon = item.find(':');
        if (colon == std::string_view::npos) {
            return invalid();
        }
        std::uint64_t degree = 0, count = 0;
        const auto parse = [](std::string_view digits, std::uint64_t& out) {
            const auto [end_of_number, error] =
                std::from_chars(digits.data(), digits.data() + digits.size(), out);
            return !digits.empty() && error == std::errc() &&
                   end_of_number == digits.data() + digits.size();
        };
        if (!parse(item.substr(0, colon), degree) || !parse(item.substr(colon + 1), count) ||
            degree > (1u << 20)) {
            return invalid();
        }
        histogram.resize(std::max<std::size_t>(histogram.size(), degree + 1), 0);
        histogram[degree] = count;
        text.remove_prefix(std::min(end + 1, text.size()));
    }
    return histogram;
}

Result<Catalog> Catalog::open(const CatalogLocation& location, const CatalogOptions& options) {
    DatabaseOptions db_options;
    db_options.mode =
        options.access == CatalogAccess::create ? OpenMode::create : OpenMode::read_only;
    db_options.busy_timeout_ms = options.busy_timeout_ms;
    const auto missing = [&] {
        return make_error(ErrorCode::not_found,
                          "no catalog at " + location.display() +
                              " (nothing archived there yet: see pmc add and pmcd, --db, $PMC_DB)");
    };
    auto opened = Database::open(location, db_options);
    if (!opened.ok() && opened.error().code == ErrorCode::not_found)
        return missing();
    PMC_TRY_ASSIGN(Database db, std::move(opened));
    if (options.access == CatalogAccess::create) {
        PMC_TRY(migrate(db));
        return Catalog(std::move(db));
    }
    PMC_TRY_ASSIGN(const int version, schema_version(db));
    // A PostgreSQL database exists before any catalog is in it: no tables is no catalog.
    if (version == 0 && db.kind() == DatabaseKind::postgres)
        return missing();
    if (version > k_schema_version)
        PMC_TRY(migrate(db));  // fails with the message for a newer catalog
    if (version < k_schema_version) {
        return make_error(ErrorCode::unsupported_version,
                          location.display() + ": catalog schema version " +
                              std::to_string(version) + " is older than this pmc's (" +
                              std::to_string(k_schema_version) +
                              "); a reader does not migrate it: run pmcd or pmc add once");
    }
    return Catalog(std::move(db));
}

Result<Transaction> Catalog::begin_write() {
    return Transaction::begin(m_db, TransactionKind::write);
}

Result<Transaction> Catalog::begin_read() {
    return Transaction::begin(m_db, TransactionKind::read);
}

Result<std::optional<std::string>> Catalog::upsert(const CatalogEntry& entry) {
    PMC_TRY(check_entry(entry));
    PMC_TRY_ASSIGN(Transaction transaction, begin_write());
    PMC_TRY_ASSIGN(const std::optional<ExistingRow> existing, find_existing(m_db, entry.name));
    std::int64_t id = 0;
    if (existing) {
        // Update in place, so the id (and anything keyed on it) stays stable across re-archives.
        id = existing->id;
        PMC_TRY_ASSIGN(
            Statement update,
            m_db.prepare("UPDATE meshes SET " + std::string(k_assign_columns) + " WHERE id = ?23"));
        bind_entry(update, entry, now_seconds());
        update.bind(23, id);
        PMC_TRY(update.run());
    } else {
        PMC_TRY_ASSIGN(
            Statement insert,
            m_db.prepare("INSERT INTO meshes (" + std::string(k_entry_columns.substr(4)) +
                         ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, "
                         "?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22) RETURNING id"));
        bind_entry(insert, entry, now_seconds());
        PMC_TRY_ASSIGN(const bool returned, insert.step());
        if (!returned)
            return make_error(ErrorCode::internal, m_db.name() + ": INSERT returned no id");
        id = insert.column_int(0);
        PMC_TRY(insert.run());  // to its end: a SQLite statement left mid-way stays open
    }
    PMC_TRY(insert_lods(m_db, id, entry.lods));
    PMC_TRY(transaction.commit());
    std::optional<std::string> replaced;
    const std::string* now_at = entry.stream ? &entry.stream->location : nullptr;
    if (existing && existing->location && (now_at == nullptr || *now_at != *existing->location)) {
        replaced = existing->location;
    }
    return replaced;
}

Status Catalog::record_failure(const CatalogEntry& entry) {
    if (entry.status != EntryStatus::failed) {
        return make_error(ErrorCode::invalid_argument,
                          "record_failure for \"" + entry.name + "\" with status archived");
    }
    PMC_TRY(check_archive_name(entry.name));
    PMC_TRY_ASSIGN(Transaction transaction, begin_write());
    PMC_TRY_ASSIGN(const std::optional<ExistingRow> existing, find_existing(m_db, entry.name));
    if (existing && existing->location) {
        // Keep the good stream, its counts and LODs; record what the last attempt saw.
        PMC_TRY_ASSIGN(Statement update,
                       m_db.prepare("UPDATE meshes SET status = 'failed', error = ?1, "
                                    "source_path = ?2, source_size = ?3, source_mtime_ns = ?4, "
                                    "content_hash = ?5, updated_at = ?6 WHERE id = ?7"));
        update.bind(1, entry.error).bind(2, entry.source_path).bind(3, entry.stamp.size);
        update.bind(4, entry.stamp.mtime_ns).bind(5, hash_to_hex(entry.stamp.content_hash));
        update.bind(6, now_seconds()).bind(7, existing->id);
        PMC_TRY(update.run());
    } else {
        CatalogEntry without_stream = entry;
        without_stream.stream.reset();
        without_stream.lods.clear();
        PMC_TRY(upsert(without_stream));
    }
    return transaction.commit();
}

Result<std::vector<LodRow>> Catalog::load_lods(std::int64_t mesh_id) {
    PMC_TRY_ASSIGN(Statement select,
                   m_db.prepare("SELECT " + std::string(k_lod_columns) +
                                " FROM lods WHERE mesh_id = ?1 ORDER BY lod_index"));
    select.bind(1, mesh_id);
    std::vector<LodRow> lods;
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, select.step());
        if (!has_row) {
            return lods;
        }
        lods.push_back(read_lod_row(select));
    }
}

Result<std::optional<CatalogEntry>> Catalog::load_entry_where(std::string_view where,
                                                              std::string_view argument) {
    PMC_TRY_ASSIGN(Statement select, m_db.prepare("SELECT " + std::string(k_entry_columns) +
                                                  " FROM meshes WHERE " + std::string(where)));
    select.bind(1, argument);
    PMC_TRY_ASSIGN(const bool found, select.step());
    if (!found) {
        return std::optional<CatalogEntry>{};
    }
    PMC_TRY_ASSIGN(CatalogEntry entry, read_entry(select));
    PMC_TRY_ASSIGN(entry.lods, load_lods(entry.id));
    return std::optional<CatalogEntry>{std::move(entry)};
}

Result<std::optional<CatalogEntry>> Catalog::get(std::string_view name) {
    // One snapshot for the entry and its LODs, so a concurrent replace is never seen half-done.
    PMC_TRY_ASSIGN(Transaction snapshot, begin_read());
    PMC_TRY_ASSIGN(std::optional<CatalogEntry> entry, load_entry_where("name = ?1", name));
    PMC_TRY(snapshot.commit());
    return entry;
}

Result<CatalogEntry> Catalog::find(std::string_view query) {
    PMC_TRY_ASSIGN(Transaction snapshot, begin_read());
    PMC_TRY_ASSIGN(std::optional<CatalogEntry> exact, load_entry_where("name = ?1", query));
    if (exact) {
        PMC_TRY(snapshot.commit());
        return std::move(*exact);
    }
    // Suffix at a '/' boundary, among the names whose last component is the query's (the index
    // of schema version 6); substr() and length() count characters on both sides, and the
    // positions are counted from the start (PostgreSQL's substr has no negative positions).
    const std::size_t last_slash = query.rfind('/');
    const std::string_view leaf =
        last_slash == std::string_view::npos ? query : query.substr(last_slash + 1);
    PMC_TRY_ASSIGN(Statement suffix,
                   m_db.prepare("SELECT name FROM meshes WHERE " + std::string(k_leaf_expression) +
                                " = ?2 AND length(name) > length(?1) AND "
                                "substr(name, length(name) - length(?1) + 1) = ?1 AND "
                                "substr(name, length(name) - length(?1), 1) = '/' ORDER BY name"));
    suffix.bind(1, query).bind(2, leaf);
    std::vector<std::string> matches;
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, suffix.step());
        if (!has_row) {
            break;
        }
        matches.push_back(suffix.column_text(0));
    }
    if (matches.size() == 1) {
        PMC_TRY_ASSIGN(std::optional<CatalogEntry> entry,
                       load_entry_where("name = ?1", matches[0]));
        PMC_TRY(snapshot.commit());
        if (entry) {
            return std::move(*entry);
        }
    }
    if (matches.size() > 1) {
        return make_error(ErrorCode::invalid_argument,
                          "model \"" + std::string(query) + "\" is ambiguous: " +
                              join_names(matches, 10) + "; give more of the name");
    }
    PMC_TRY_ASSIGN(const std::vector<std::string> close, close_matches(query));
    std::string message = "no model \"" + std::string(query) + "\" in " + m_db.name();
    if (!close.empty()) {
        message += "; did you mean: " + join_names(close, close.size()) + "?";
    }
    return make_error(ErrorCode::not_found, std::move(message));
}

Result<std::vector<std::string>> Catalog::close_matches(std::string_view query, std::size_t limit) {
    PMC_TRY_ASSIGN(Statement select, m_db.prepare("SELECT name FROM meshes"));
    std::vector<std::string> names;
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, select.step());
        if (!has_row) {
            break;
        }
        names.push_back(select.column_text(0));
    }
    return nearest_names(query, names, limit);
}

Result<std::vector<CatalogEntry>> Catalog::list() {
    PMC_TRY_ASSIGN(Statement select, m_db.prepare("SELECT " + std::string(k_entry_columns) +
                                                  " FROM meshes ORDER BY name"));
    std::vector<CatalogEntry> entries;
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, select.step());
        if (!has_row) {
            return entries;
        }
        PMC_TRY_ASSIGN(CatalogEntry entry, read_entry(select));
        entries.push_back(std::move(entry));
    }
}

Result<std::optional<LodRow>> Catalog::lod_within_budget(std::int64_t mesh_id,
                                                         std::uint64_t max_bytes) {
    constexpr auto k_max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    PMC_TRY_ASSIGN(Statement select,
                   m_db.prepare("SELECT " + std::string(k_lod_columns) +
                                " FROM lods WHERE mesh_id = ?1 AND byte_end <= ?2 "
                                "ORDER BY lod_index DESC LIMIT 1"));
    select.bind(1, mesh_id).bind(2, std::min(max_bytes, k_max));
    PMC_TRY_ASSIGN(const bool found, select.step());
    if (!found) {
        return std::optional<LodRow>{};
    }
    return std::optional<LodRow>{read_lod_row(select)};
}

Result<std::optional<std::string>> Catalog::remove(std::string_view name) {
    PMC_TRY_ASSIGN(Transaction transaction, begin_write());
    PMC_TRY_ASSIGN(const std::optional<ExistingRow> existing, find_existing(m_db, name));
    if (!existing) {
        return make_error(ErrorCode::not_found, "no model \"" + std::string(name) + "\" to remove");
    }
    PMC_TRY_ASSIGN(Statement erase, m_db.prepare("DELETE FROM meshes WHERE id = ?1"));
    erase.bind(1, existing->id);
    PMC_TRY(erase.run());
    PMC_TRY(transaction.commit());
    return existing->location;
}

Result<bool> Catalog::references(std::string_view location) {
    PMC_TRY_ASSIGN(Statement select,
                   m_db.prepare("SELECT count(*) FROM (SELECT 1 FROM meshes WHERE "
                                "stream_location = ?1 LIMIT 1) AS used"));
    select.bind(1, location);
    PMC_TRY(select.step());
    return select.column_int(0) != 0;
}

Result<std::vector<std::string>> Catalog::referenced_locations() {
    PMC_TRY_ASSIGN(Statement select,
                   m_db.prepare("SELECT DISTINCT stream_location FROM meshes "
                                "WHERE stream_location IS NOT NULL ORDER BY stream_location"));
    std::vector<std::string> locations;
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, select.step());
        if (!has_row) {
            return locations;
        }
        locations.push_back(select.column_text(0));
    }
}

Result<std::optional<std::filesystem::path>> Catalog::recorded_store() {
    PMC_TRY_ASSIGN(Statement select,
                   m_db.prepare("SELECT value FROM meta WHERE key = 'store_dir'"));
    PMC_TRY_ASSIGN(const bool found, select.step());
    if (!found) {
        return std::optional<std::filesystem::path>{};
    }
    return std::optional<std::filesystem::path>{select.column_text(0)};
}

Status Catalog::record_store(const std::filesystem::path& store_dir) {
    PMC_TRY_ASSIGN(Statement insert,
                   m_db.prepare("INSERT INTO meta (key, value) VALUES ('store_dir', ?1) "
                                "ON CONFLICT (key) DO UPDATE SET value = excluded.value"));
    insert.bind(1, store_dir.string());
    return insert.run();
}

std::size_t Catalog::entry_count_hint() {
    auto count = m_db.query_int("SELECT count(*) FROM meshes");
    return count.ok() ? static_cast<std::size_t>(*count) : 0;
}

}  // namespace pmc::storage
