// The distortion measurement run beside the decimation (concurrency.hpp, lod_distortion.hpp):
// on threads of a test pool that runs each job on a thread of its own and every for_each()
// out of order on two threads, the streams and the unrounded figures must be those of the
// serial encode, bit for bit, and an exception thrown in a job must reach encode()'s caller.

#include <gtest/gtest.h>

#include <atomic>
#include <exception>
#include <new>
#include <thread>
#include <vector>

#include "distortion.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/concurrency.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

class ThreadJob final : public Concurrency::Job {
  public:
    explicit ThreadJob(std::function<void()> task)
        : m_thread([this, task = std::move(task)] {
              try {
                  task();
              } catch (...) {
                  m_error = std::current_exception();
              }
          }) {}
    ~ThreadJob() override {
        if (m_thread.joinable())
            m_thread.join();
    }
    void join() override {
        m_thread.join();
        if (m_error)
            std::rethrow_exception(m_error);
    }

  private:
    std::exception_ptr m_error;
    std::thread m_thread;  // after m_error, which its task writes
};

// Jobs on threads of their own; for_each() on two threads, one taking the even indices from
// the top down, the other the odd ones from the bottom up. With throw_in_for_each, for_each()
// throws std::bad_alloc instead, as a body out of memory would.
class TestPool final : public Concurrency {
  public:
    explicit TestPool(bool throw_in_for_each = false) : m_throw(throw_in_for_each) {}

    std::unique_ptr<Job> start(std::function<void()> task) override {
        ++jobs;
        return std::make_unique<ThreadJob>(std::move(task));
    }

    void for_each(std::size_t count, const std::function<void(std::size_t)>& body) override {
        ++loops;
        if (m_throw)
            throw std::bad_alloc();
        std::thread even([&] {
            for (std::size_t i = (count - 1) / 2 * 2 + 2; i >= 2; i -= 2)
                body(i - 2);
        });
        for (std::size_t i = 1; i < count; i += 2)
            body(i);
        even.join();
    }

    std::atomic<int> jobs{0}, loops{0};

  private:
    bool m_throw;
};

TEST(ConcurrentMeasurement, StreamsAreTheBytesOfTheSerialEncode) {
    // Triangles, polygons, holes, and two surfaces cut before they are encoded: one that is
    // not 2-manifold, one with texture seams.
    std::vector<Mesh> inputs{
        io::synthetic::bumpy_sphere(4, 7), io::synthetic::mixed_degree_surface(20),
        io::synthetic::grid_with_holes(30, 4), io::synthetic::odd_meshes().back().mesh};
    for (io::synthetic::NamedMesh& named : io::synthetic::attribute_meshes()) {
        if (named.name == "everything")
            inputs.push_back(std::move(named.mesh));
    }
    ASSERT_EQ(inputs.size(), 5u);
    for (const Mesh& input : inputs) {
        const auto serial = encode(input, {});
        ASSERT_TRUE(serial.ok()) << serial.error().message;
        TestPool pool;
        EncodeOptions options;
        options.concurrency = &pool;
        const auto concurrent = encode(input, options);
        ASSERT_TRUE(concurrent.ok()) << concurrent.error().message;
        EXPECT_EQ(concurrent->bytes, serial->bytes);
        // A job for every LOD the surface has (a restore LOD gets the full LOD's figures) and
        // one for the distances back, whose queries run in batches.
        int measured = 1;
        for (const LodInfo& lod : serial->info.lods)
            measured += lod.restores_input ? 0 : 1;
        EXPECT_EQ(pool.jobs.load(), measured);
        EXPECT_GT(pool.loops.load(), 0);
    }
}

// The stream rounds the figures up to 0.1%: the meter's own figures are compared here.
TEST(ConcurrentMeasurement, TheMetersFiguresAreTheSerialOnesBitForBit) {
    const Mesh reference = triangulate(io::synthetic::bumpy_sphere(4, 3), Triangulation::surface);
    TestPool pool;
    DistortionMeter serial(reference.positions, reference.face_indices, 3000);
    DistortionMeter concurrent(reference.positions, reference.face_indices, 3000, &pool);
    for (const int subdivisions : {1, 2, 3}) {
        const Mesh lod =
            triangulate(io::synthetic::bumpy_sphere(subdivisions, 9), Triangulation::surface);
        serial.add(lod.positions, lod.face_indices);
        concurrent.add(lod.positions, lod.face_indices);
    }
    const std::vector<SurfaceDistance> expected = serial.results();
    const std::vector<SurfaceDistance> got = concurrent.results();
    ASSERT_EQ(got.size(), 3u);
    for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_GT(expected[k].rms, 0.0);
        EXPECT_EQ(got[k], expected[k]) << k;
    }
    EXPECT_GT(pool.loops.load(), 3);  // forward queries per LOD, and the backward pass
}

TEST(ConcurrentMeasurement, AnExceptionInAJobReachesTheCaller) {
    TestPool pool(true);
    EncodeOptions options;
    options.concurrency = &pool;
    EXPECT_THROW((void)encode(io::synthetic::bumpy_sphere(3, 1), options), std::bad_alloc);
    EXPECT_GT(pool.jobs.load(), 0);
}

}  // namespace
}  // namespace pmc::codec
