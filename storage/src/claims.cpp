#include "pmc/storage/claims.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <charconv>
#include <chrono>
#include <climits>
#include <random>

#include "pmc/storage/catalog.hpp"
#include "pmc/storage/statement.hpp"

namespace pmc::storage {

namespace {

// $PMC_WORKER_HOST, else the host's name: the host part of worker ids (hosts whose names are not
// unique, such as containers that share one, set it).
std::string host_name() {
    if (const char* given = std::getenv("PMC_WORKER_HOST"); given != nullptr && given[0] != '\0')
        return given;
    char host[HOST_NAME_MAX + 1] = {};
    if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0')
        return "unknown-host";
    return host;
}

// Whether `holder` ("host:pid:random") is a process of this host that no longer runs.
bool is_dead_local_worker(std::string_view holder) {
    const std::size_t first = holder.find(':');
    const std::size_t second =
        first == std::string_view::npos ? first : holder.find(':', first + 1);
    if (second == std::string_view::npos || holder.substr(0, first) != host_name())
        return false;
    const std::string_view digits = holder.substr(first + 1, second - first - 1);
    pid_t pid = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (error != std::errc() || end != digits.data() + digits.size() || pid <= 0)
        return false;
    return ::kill(pid, 0) != 0 && errno == ESRCH;
}

}  // namespace

std::string make_worker_id() {
    std::random_device random;
    const std::uint64_t nonce = (std::uint64_t{random()} << 32) ^ random();
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(nonce));
    return host_name() + ":" + std::to_string(getpid()) + ":" + suffix;
}

std::int64_t unix_now_ms() {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

Result<ClaimOutcome> Claims::claim(std::string_view source, std::int64_t now_ms,
                                   std::int64_t lease_ms) {
    Database& db = m_catalog.database();
    ClaimOutcome outcome;
    {
        // The update happens only on an expired or own lease; RETURNING gives a row exactly
        // when the insert or the update happened.
        PMC_TRY_ASSIGN(Statement take,
                       db.prepare("INSERT INTO claims (source_path, worker, expires_at) "
                                  "VALUES (?, ?, ?) ON CONFLICT (source_path) DO UPDATE SET "
                                  "worker = excluded.worker, expires_at = excluded.expires_at "
                                  "WHERE claims.expires_at <= ? OR claims.worker = excluded.worker "
                                  "RETURNING worker"));
        take.bind(1, source).bind(2, m_worker).bind(3, now_ms + lease_ms).bind(4, now_ms);
        PMC_TRY_ASSIGN(const bool row, take.step());
        if (row) {
            PMC_TRY_ASSIGN(const bool more, take.step());
            (void)more;
            outcome.claimed = true;
            outcome.holder = m_worker;
            outcome.expires_at_ms = now_ms + lease_ms;
            return outcome;
        }
    }
    PMC_TRY_ASSIGN(Statement look,
                   db.prepare("SELECT worker, expires_at FROM claims WHERE source_path = ?"));
    look.bind(1, source);
    PMC_TRY_ASSIGN(const bool found, look.step());
    if (found) {
        outcome.holder = look.column_text(0);
        outcome.expires_at_ms = look.column_int(1);
        look.reset();
        if (is_dead_local_worker(outcome.holder)) {
            // A worker of this host that died (a pmcd restarted after a crash) holds nothing:
            // its claim is taken over at once, from that holder only.
            PMC_TRY_ASSIGN(Statement steal,
                           db.prepare("UPDATE claims SET worker = ?, expires_at = ? "
                                      "WHERE source_path = ? AND worker = ? RETURNING worker"));
            steal.bind(1, m_worker)
                .bind(2, now_ms + lease_ms)
                .bind(3, source)
                .bind(4, outcome.holder);
            PMC_TRY_ASSIGN(const bool stolen, steal.step());
            if (stolen) {
                PMC_TRY_ASSIGN(const bool more, steal.step());
                (void)more;
                outcome.claimed = true;
                outcome.holder = m_worker;
                outcome.expires_at_ms = now_ms + lease_ms;
            }
        }
    } else {
        // Released between the two statements: free now, the caller may try again at once.
        outcome.expires_at_ms = now_ms;
    }
    return outcome;
}

Result<std::uint64_t> Claims::renew_all(std::int64_t now_ms, std::int64_t lease_ms) {
    PMC_TRY_ASSIGN(Statement renew,
                   m_catalog.database().prepare("UPDATE claims SET expires_at = ? WHERE worker = ? "
                                                "RETURNING source_path"));
    renew.bind(1, now_ms + lease_ms).bind(2, m_worker);
    std::uint64_t count = 0;
    for (;;) {
        PMC_TRY_ASSIGN(const bool row, renew.step());
        if (!row)
            break;
        ++count;
    }
    return count;
}

Status Claims::release(std::string_view source) {
    PMC_TRY_ASSIGN(Statement drop, m_catalog.database().prepare(
                                       "DELETE FROM claims WHERE source_path = ? AND worker = ?"));
    drop.bind(1, source).bind(2, m_worker);
    return drop.run();
}

Status Claims::release_all() {
    PMC_TRY_ASSIGN(Statement drop,
                   m_catalog.database().prepare("DELETE FROM claims WHERE worker = ?"));
    drop.bind(1, m_worker);
    return drop.run();
}

}  // namespace pmc::storage
