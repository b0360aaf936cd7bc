#include "pmc/storage/claims.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>

#include "pmc/storage/catalog.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

constexpr std::int64_t k_lease = 10'000;

class ClaimsTest : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        if (IsSkipped())
            return;
        for (auto* slot : {&m_first, &m_second}) {
            auto opened = Catalog::open(catalog_location());
            ASSERT_TRUE(opened.ok()) << opened.error().message;
            slot->emplace(std::move(opened).value());
        }
    }
    // Two workers, each on a connection of its own, as two processes would be.
    Catalog& first() { return *m_first; }
    Catalog& second() { return *m_second; }

    static ClaimOutcome claim(Claims& claims, std::int64_t now) {
        auto outcome = claims.claim("/srv/meshes/lion.obj", now, k_lease);
        EXPECT_TRUE(outcome.ok()) << outcome.error().message;
        return outcome.ok() ? *outcome : ClaimOutcome{};
    }

  private:
    std::optional<Catalog> m_first, m_second;
};

TEST_P(ClaimsTest, ASourceHeldByOneWorkerIsRefusedToAnotherUntilItsLeaseEnds) {
    Claims a(first(), "host-a:1:x"), b(second(), "host-b:2:y");
    const std::int64_t t0 = 1'000'000;
    const ClaimOutcome taken = claim(a, t0);
    EXPECT_TRUE(taken.claimed);
    EXPECT_EQ(taken.expires_at_ms, t0 + k_lease);

    const ClaimOutcome refused = claim(b, t0 + 1);
    EXPECT_FALSE(refused.claimed);
    EXPECT_EQ(refused.holder, "host-a:1:x");
    EXPECT_EQ(refused.expires_at_ms, t0 + k_lease);
    EXPECT_FALSE(claim(b, t0 + k_lease - 1).claimed);

    // The holder stopped renewing (it died): once the lease is over the source changes hands.
    const ClaimOutcome taken_over = claim(b, t0 + k_lease);
    EXPECT_TRUE(taken_over.claimed);
    EXPECT_EQ(taken_over.holder, "host-b:2:y");
    EXPECT_FALSE(claim(a, t0 + k_lease + 1).claimed);
}

TEST_P(ClaimsTest, RenewingKeepsEveryClaimOfTheWorkerAndReleasingFreesItAtOnce) {
    Claims a(first(), "host-a:1:x"), b(second(), "host-b:2:y");
    const std::int64_t t0 = 5'000'000;
    ASSERT_TRUE(claim(a, t0).claimed);
    ASSERT_TRUE(a.claim("/srv/meshes/other.obj", t0, k_lease)->claimed);
    ASSERT_TRUE(b.claim("/srv/meshes/third.obj", t0, k_lease)->claimed);

    auto renewed = a.renew_all(t0 + k_lease / 2, k_lease);
    ASSERT_TRUE(renewed.ok()) << renewed.error().message;
    EXPECT_EQ(*renewed, 2u);                       // its own two, not b's
    EXPECT_FALSE(claim(b, t0 + k_lease).claimed);  // the renewed lease still runs
    EXPECT_TRUE(claim(a, t0 + k_lease).claimed);   // the holder's own claim renews too

    ASSERT_TRUE(b.release("/srv/meshes/lion.obj").ok());  // not b's: changes nothing
    EXPECT_FALSE(claim(b, t0 + k_lease + 1).claimed);
    ASSERT_TRUE(a.release("/srv/meshes/lion.obj").ok());
    EXPECT_TRUE(claim(b, t0 + k_lease + 1).claimed);

    ASSERT_TRUE(a.release_all().ok());
    EXPECT_TRUE(b.claim("/srv/meshes/other.obj", t0 + k_lease + 2, k_lease)->claimed);
    auto left = a.renew_all(t0 + k_lease + 3, k_lease);
    ASSERT_TRUE(left.ok());
    EXPECT_EQ(*left, 0u);
}

TEST_P(ClaimsTest, AClaimOfAProcessOfThisHostThatNoLongerRunsIsTakenOverAtOnce) {
    // A process that has exited: its pid names no running process (until reused, which the
    // test cannot rule out but which takes the whole pid space to come round).
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0)
        _exit(0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);

    const std::string own = make_worker_id();
    const std::string host = own.substr(0, own.find(':'));
    Claims dead(first(), host + ":" + std::to_string(child) + ":0123");
    Claims live_elsewhere(first(), "another-host:" + std::to_string(child) + ":4567");
    Claims me(second(), own);
    const std::int64_t t0 = 9'000'000;
    ASSERT_TRUE(claim(dead, t0).claimed);
    EXPECT_TRUE(claim(me, t0 + 1).claimed);

    // The same pid on another host says nothing about that host's process: its lease holds.
    ASSERT_TRUE(me.release("/srv/meshes/lion.obj").ok());
    ASSERT_TRUE(claim(live_elsewhere, t0 + 2).claimed);
    EXPECT_FALSE(claim(me, t0 + 3).claimed);
}

INSTANTIATE_TEST_SUITE_P(Backends, ClaimsTest, PMC_CATALOG_BACKENDS);

TEST(WorkerId, NamesTheHostAndTheProcessAndDiffersBetweenCalls) {
    const std::string id = make_worker_id();
    const std::string pid = std::to_string(getpid());
    EXPECT_NE(id.find(':' + pid + ':'), std::string::npos) << id;
    EXPECT_NE(id, make_worker_id());
}

}  // namespace
}  // namespace pmc::storage
