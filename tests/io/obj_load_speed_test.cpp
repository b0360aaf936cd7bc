// How fast a 1M-face ASCII OBJ loads. Timing is not a test (the house style keeps it out of the
// suite), so this is DISABLED_ and asserts nothing; run it by hand in a release build:
//   pmc_io_tests --gtest_also_run_disabled_tests --gtest_filter='*ObjLoadSpeed*'
// It writes a ~1M-triangle grid (six-decimal coordinates, like real scanner output) to a
// temporary directory, then times read_mesh_file (read + parse) and validate_mesh.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"
#include "temp_dir.hpp"

namespace pmc::io {
namespace {

// An n x n grid of quads split into triangles: 2 n^2 faces, (n + 1)^2 vertices.
Mesh triangle_grid(std::uint32_t n) {
    Mesh mesh;
    mesh.positions.reserve((n + 1) * (n + 1));
    for (std::uint32_t j = 0; j <= n; ++j) {
        for (std::uint32_t i = 0; i <= n; ++i) {
            const double x = i / static_cast<double>(n);
            const double y = j / static_cast<double>(n);
            const double z = 0.1 * std::sin(17.0 * x) * std::cos(13.0 * y);
            auto six_decimals = [](double value) { return std::round(value * 1e6) / 1e6; };
            mesh.positions.push_back({six_decimals(x), six_decimals(y), six_decimals(z)});
        }
    }
    for (std::uint32_t j = 0; j < n; ++j) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i;
            mesh.add_face({a, a + 1, a + n + 2});
            mesh.add_face({a, a + n + 2, a + n + 1});
        }
    }
    return mesh;
}

// Wall-clock and process CPU seconds of one call; on a shared machine the CPU figure is the
// one that does not depend on what the neighbours run.
struct Timing {
    double wall = 0.0;
    double cpu = 0.0;
};

template <typename Work>
Timing time_of(Work work) {
    const auto wall_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    work();
    Timing timing;
    timing.cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    timing.wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return timing;
}

void print_best(const char* what, std::vector<Timing> runs) {
    auto by_wall = [](const Timing& a, const Timing& b) { return a.wall < b.wall; };
    auto by_cpu = [](const Timing& a, const Timing& b) { return a.cpu < b.cpu; };
    const double best_wall = std::min_element(runs.begin(), runs.end(), by_wall)->wall;
    const double best_cpu = std::min_element(runs.begin(), runs.end(), by_cpu)->cpu;
    std::sort(runs.begin(), runs.end(), by_wall);
    std::cout << "[ speed    ] " << what << ": best " << best_wall << " s wall (median "
              << runs[runs.size() / 2].wall << " s), best " << best_cpu << " s CPU\n";
}

class ObjLoadSpeed : public test::TempDirTest {};

TEST_F(ObjLoadSpeed, DISABLED_OneMillionFaces) {
    const Mesh mesh = triangle_grid(708);  // 1,002,528 faces
    const auto path = temp_path() / "grid.obj";
    ASSERT_TRUE(write_mesh_file(mesh, path).ok());
    const std::string bytes = format_mesh(mesh, MeshFormat::obj);
    std::cout << "[ speed    ] " << mesh.face_count() << " faces, " << mesh.vertex_count()
              << " vertices, " << static_cast<double>(bytes.size()) / 1e6 << " MB OBJ\n";
    std::vector<Timing> load;
    std::vector<Timing> parse;
    std::vector<Timing> validate;
    for (int run = 0; run < 7; ++run) {
        Result<Mesh> loaded = make_error(ErrorCode::internal, "not run");
        load.push_back(time_of([&] { loaded = read_mesh_file(path); }));
        ASSERT_TRUE(loaded.ok()) << loaded.error().message;
        ASSERT_EQ(loaded->face_count(), mesh.face_count());
        parse.push_back(time_of([&] { loaded = parse_mesh(bytes, MeshFormat::obj, "grid.obj"); }));
        ASSERT_TRUE(loaded.ok());
        Status valid;
        validate.push_back(time_of([&] { valid = validate_mesh(*loaded); }));
        ASSERT_TRUE(valid.ok()) << valid.error().message;
    }
    print_best("read_mesh_file (read + parse)", load);
    print_best("parse_mesh (in memory)", parse);
    print_best("validate_mesh", validate);
}

}  // namespace
}  // namespace pmc::io
