// codec::Concurrency on oneTBB (tbb_concurrency.hpp): what the encoder relies on from it, and
// an encode on it giving the serial encode's bytes.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"

namespace pmc::parallel {
namespace {

TEST(TbbConcurrency, ForEachCallsEveryIndexOnce) {
    std::vector<std::atomic<int>> calls(1000);
    tbb_concurrency().for_each(calls.size(), [&](std::size_t i) { ++calls[i]; });
    for (std::size_t i = 0; i < calls.size(); ++i)
        EXPECT_EQ(calls[i].load(), 1) << i;
}

TEST(TbbConcurrency, JoinWaitsForTheTaskAndRethrowsWhatItThrew) {
    std::atomic<bool> ran{false};
    auto job = tbb_concurrency().start([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ran = true;
    });
    job->join();
    EXPECT_TRUE(ran.load());
    auto failing = tbb_concurrency().start([] { throw std::runtime_error("out of luck"); });
    EXPECT_THROW(failing->join(), std::runtime_error);
}

TEST(TbbConcurrency, AJobNotJoinedIsWaitedForByItsDestructor) {
    std::atomic<bool> ran{false};
    {
        auto job = tbb_concurrency().start([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            ran = true;
        });
    }
    EXPECT_TRUE(ran.load());
    {
        auto failing = tbb_concurrency().start([] { throw std::runtime_error("dropped"); });
    }  // the exception is dropped, not thrown from the destructor
}

TEST(TbbConcurrency, AnEncodeOnItGivesTheSerialEncodesBytes) {
    const Mesh input = io::synthetic::bumpy_sphere(4, 2);
    const auto serial = codec::encode(input, {});
    ASSERT_TRUE(serial.ok()) << serial.error().message;
    codec::EncodeOptions options;
    options.concurrency = &tbb_concurrency();
    const auto concurrent = codec::encode(input, options);
    ASSERT_TRUE(concurrent.ok()) << concurrent.error().message;
    EXPECT_EQ(concurrent->bytes, serial->bytes);
}

}  // namespace
}  // namespace pmc::parallel
