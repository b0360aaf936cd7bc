#include "pmc/storage/archiver.hpp"

#include <chrono>
#include <set>

#include "pmc/codec/codec.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/stream_store.hpp"

namespace pmc::storage {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string absolute_string(const std::filesystem::path& path) {
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    return (ec ? path : absolute.lexically_normal()).string();
}

std::string options_text(const codec::EncodeOptions& options) {
    return "bits=" + std::to_string(options.bits) +
           " cp=" + std::to_string(int{options.connectivity_prediction}) +
           " curv=" + std::to_string(int{options.curvature_prediction}) +
           " lift=" + std::to_string(int{options.lifting}) +
           " aq=" + std::to_string(int{options.adaptive_quantization}) +
           (options.exact_positions ? " positions=exact" : " positions=quantized") +
           (options.exact_attributes ? std::string(" attributes=exact")
                                     : " attribute-bits=" + std::to_string(options.attribute_bits) +
                                           " normal-bits=" + std::to_string(options.normal_bits));
}

CatalogEntry entry_for(const PreparedArchive& prepared) {
    CatalogEntry entry;
    entry.name = prepared.request.name;
    entry.source_path = absolute_string(prepared.request.source);
    entry.stamp = prepared.stamp;
    entry.input_format = prepared.input_format;
    entry.vertices = prepared.vertices;
    entry.faces = prepared.faces;
    entry.degree_histogram = format_degree_histogram(prepared.degree_histogram);
    entry.not_kept = prepared.not_kept;
    entry.encoder_options = options_text(prepared.request.options);
    entry.status = prepared.failed() ? EntryStatus::failed : EntryStatus::archived;
    entry.error = prepared.error ? prepared.error->message : std::string();
    entry.draco_bytes = prepared.draco_bytes;
    if (prepared.draco_bytes) {
        entry.draco_encode_seconds = prepared.draco_encode_seconds;
        entry.draco_decode_seconds = prepared.draco_decode_seconds;
    }
    entry.encode_seconds = prepared.encode_seconds;
    entry.total_seconds = prepared.total_seconds;
    if (prepared.encoded) {
        const auto& lods = prepared.encoded->info.lods;
        for (std::size_t i = 0; i < lods.size(); ++i) {
            entry.lods.push_back(LodRow{static_cast<std::uint32_t>(i), lods[i].byte_end,
                                        lods[i].vertices, lods[i].faces, lods[i].distortion});
        }
    }
    return entry;
}

}  // namespace

Result<ArchiveOutcome> Archiver::commit(const PreparedArchive& prepared) {
    const auto start = Clock::now();
    ArchiveOutcome outcome;
    outcome.name = prepared.request.name;
    outcome.source_bytes = prepared.stamp.size;
    outcome.draco_bytes = prepared.draco_bytes;
    outcome.not_kept = prepared.not_kept;
    CatalogEntry entry = entry_for(prepared);
    if (prepared.failed() || !prepared.encoded) {
        entry.status = EntryStatus::failed;
        outcome.status = EntryStatus::failed;
        outcome.error = prepared.error.value_or(make_error(
            ErrorCode::internal, prepared.request.source.string() + ": nothing was encoded"));
        entry.error = outcome.error->message;
        PMC_TRY(m_catalog.record_failure(entry));
        PMC_TRY_ASSIGN(const std::optional<CatalogEntry> now, m_catalog.get(entry.name));
        outcome.kept_previous_stream = now && now->has_stream();
        outcome.seconds = prepared.total_seconds + seconds_since(start);
        return outcome;
    }
    std::optional<std::string> replaced;
    {
        // The stream is durable before the row that points at it commits; both under the write
        // lock, so no concurrent cleanup sees the new file unreferenced.
        PMC_TRY_ASSIGN(Transaction transaction, m_catalog.begin_write());
        PMC_TRY_ASSIGN(const StoredStream stored, m_store.put(prepared.encoded->bytes));
        entry.stream = StreamRef{stored.location, stored.bytes, prepared.stamp.size};
        outcome.unchanged_stream = stored.reused;
        outcome.stream_bytes = stored.bytes;
        PMC_TRY_ASSIGN(replaced, m_catalog.upsert(entry));
        PMC_TRY(transaction.commit());
    }
    if (replaced) {
        // After the commit only: had the commit failed, the old row would still need this file.
        PMC_TRY_ASSIGN(Transaction transaction, m_catalog.begin_write());
        PMC_TRY_ASSIGN(const bool still_used, m_catalog.references(*replaced));
        if (!still_used) {
            PMC_TRY(m_store.remove(*replaced));
        }
        PMC_TRY(transaction.commit());
    }
    outcome.status = EntryStatus::archived;
    outcome.seconds = prepared.total_seconds + seconds_since(start);
    return outcome;
}

Result<bool> Archiver::is_unchanged(const std::filesystem::path& source, const std::string& name,
                                    const io::OpenOptions& open) {
    PMC_TRY_ASSIGN(const std::optional<CatalogEntry> entry, m_catalog.get(name));
    if (!entry || entry->source_path != absolute_string(source)) {
        return false;
    }
    PMC_TRY_ASSIGN(const io::FileInfo times, io::regular_file_info(source));
    if (times.size != entry->stamp.size || times.mtime_ns != entry->stamp.mtime_ns) {
        return false;
    }
    PMC_TRY_ASSIGN(const SourceStamp stamp, stamp_file(source, open));
    if (!(stamp == entry->stamp))
        return false;
    // An unchanged source whose stream this build cannot read (written in a format version it
    // does not decode, or lost from the store) is archived again: that is what makes it
    // readable. A stream of an older stable version decodes, so it stays.
    if (entry->stream) {
        const Result<std::vector<std::uint8_t>> tag =
            m_store.read_prefix(entry->stream->location, codec::k_format_tag_bytes);
        if (!tag.ok() || !codec::is_decodable_format(*tag))
            return false;
    }
    return true;
}

Result<CleanupReport> Archiver::remove_unreferenced_streams() {
    PMC_TRY_ASSIGN(Transaction transaction, m_catalog.begin_write());
    PMC_TRY_ASSIGN(const std::vector<std::string> referenced, m_catalog.referenced_locations());
    PMC_TRY_ASSIGN(CleanupReport report, m_store.remove_unreferenced(std::set<std::string>(
                                             referenced.begin(), referenced.end())));
    PMC_TRY(transaction.commit());
    return report;
}

}  // namespace pmc::storage
