#pragma once
// Claims: which worker is archiving which source right now, so that several pmcd processes (on
// one host or on many) watching the same tree and writing one catalog archive each file once.
//
// A claim is a row of the catalog's `claims` table (schema version 5): a source path, the worker
// holding it and the end of its lease (unix milliseconds). A worker claims a source before it
// encodes it, renews all its claims while it works (well within the lease) and releases each
// once its commit is done. A worker that dies stops renewing: when the lease has run out, the
// next claim() by anyone takes the source over; a claim of a process of the claimer's own host
// that no longer runs (a pmcd restarted after a crash) is taken over at once. A claim is one
// statement, atomic on both backends (an INSERT ... ON CONFLICT whose update is allowed only on an
// expired or own lease).
//
// Time is each worker's own clock: hosts must agree on it within a small part of the lease
// (NTP does far better than the default lease of a minute).
//
// A Claims object uses the catalog's connection: one thread at a time, like the Catalog.

#include <cstdint>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::storage {

class Catalog;

// "host:pid:random": unique among the workers alive at once, and readable in `claims`. The host
// is $PMC_WORKER_HOST when set (for hosts whose names are not unique), else gethostname().
std::string make_worker_id();

// Unix time in milliseconds (the system clock, which leases are measured in).
std::int64_t unix_now_ms();

struct ClaimOutcome {
    bool claimed = false;            // the caller holds the source until `expires_at_ms`
    std::string holder;              // the worker that holds it (the caller when claimed)
    std::int64_t expires_at_ms = 0;  // the holder's lease end, as last seen
};

class Claims {
  public:
    Claims(Catalog& catalog, std::string worker)
        : m_catalog(catalog), m_worker(std::move(worker)) {}

    const std::string& worker() const { return m_worker; }

    // Claims `source` for `lease_ms` from `now_ms`: succeeds when nobody holds it, when its
    // lease has ended, or when this worker already holds it (which renews it).
    Result<ClaimOutcome> claim(std::string_view source, std::int64_t now_ms, std::int64_t lease_ms);

    // Moves the end of every lease this worker holds to now_ms + lease_ms. Returns how many.
    Result<std::uint64_t> renew_all(std::int64_t now_ms, std::int64_t lease_ms);

    // Gives the source up (a no-op when this worker does not hold it).
    Status release(std::string_view source);

    // Gives every claim of this worker up (at shutdown: abandoned work is free at once).
    Status release_all();

  private:
    Catalog& m_catalog;
    std::string m_worker;
};

}  // namespace pmc::storage
