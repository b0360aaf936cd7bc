// pmc add, encode and list given what a hostile user would: a FIFO named like a mesh, a sparse
// file whose header lies, a file over the size limit, a file outside --root, names with a
// newline, a nearly full disk. Each of issue #18's defects here hung, took gigabytes, said
// nothing or said the wrong thing; the real binaries now fail at once, cheaply, saying why.

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "temp_dir.hpp"
#include "tmpfs_mount.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class HostileFiles : public TempDirTest {
  protected:
    fs::path db() const { return temp_path() / "state" / "catalog.sqlite"; }

    ChildRun pmc(std::vector<std::string> args, std::chrono::milliseconds timeout = 60s) {
        args.insert(args.begin(), binary("cli/pmc"));
        ChildOptions options;
        options.timeout = timeout;
        return run_child(args, options);
    }
    ChildRun add(const std::vector<std::string>& files, std::vector<std::string> extra = {}) {
        std::vector<std::string> args{"add", "--no-draco-baseline", "--db", db().string()};
        args.insert(args.end(), extra.begin(), extra.end());
        args.insert(args.end(), files.begin(), files.end());
        return pmc(args, 20s);
    }
    fs::path mesh_file(const std::string& name) {
        const fs::path path = temp_path() / name;
        fs::create_directories(path.parent_path());
        EXPECT_TRUE(io::write_mesh_file(io::synthetic::tetrahedron(), path).ok());
        return path;
    }
};

// Both hung for good in open() (issue #18, defect 1).
TEST_F(HostileFiles, AFifoIsRefusedAtOnceByAddAndEncode) {
    const fs::path fifo = temp_path() / "pipe.obj";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    const ChildRun added = add({fifo.string()});
    EXPECT_FALSE(added.timed_out) << "pmc add waited on the FIFO";
    EXPECT_EQ(added.exit_code, 1);
    EXPECT_NE(added.out.find("is not a regular file: it is a FIFO"), std::string::npos)
        << added.out << added.err;
    const ChildRun encoded =
        pmc({"encode", fifo.string(), "-o", (temp_path() / "out.pmc").string()}, 20s);
    EXPECT_FALSE(encoded.timed_out) << "pmc encode waited on the FIFO";
    EXPECT_EQ(encoded.exit_code, 1);
    EXPECT_NE(encoded.err.find("it is a FIFO"), std::string::npos) << encoded.err;
}

// A 2 GiB sparse PLY whose header claims 10^9 vertices cost 2.1 GB and 13 s before it was
// refused (issue #18, defect 4). Now its header is checked after the first 64 KiB, and a file
// over --max-file-bytes is not read at all: the child's peak memory says so.
TEST_F(HostileFiles, ASparseFileWhoseHeaderLiesCostsNeitherMemoryNorTime) {
    const fs::path liar = temp_path() / "liar.ply";
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
        "property float y\nproperty float z\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n";
    {
        const int fd = ::open(liar.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ASSERT_GE(fd, 0);
        ASSERT_EQ(::write(fd, header.data(), header.size()), static_cast<ssize_t>(header.size()));
        ASSERT_EQ(::ftruncate(fd, std::int64_t{2} << 30), 0);
        ::close(fd);
    }
    // What a run that reads nothing costs, to compare with (sanitizers take their share).
    const ChildRun baseline = add({mesh_file("small.off").string()});
    ASSERT_EQ(baseline.exit_code, 0) << baseline.out << baseline.err;

    const ChildRun refused = add({liar.string()});
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_NE(refused.out.find("header declares 1000000000 'vertex' records"), std::string::npos)
        << refused.out;
    EXPECT_LT(refused.seconds, 10.0);
    EXPECT_LT(refused.max_rss_kib, baseline.max_rss_kib + 64 * 1024)
        << "peak " << refused.max_rss_kib << " KiB, a run that reads nothing "
        << baseline.max_rss_kib << " KiB";

    const ChildRun over_limit = add({liar.string()}, {"--max-file-bytes", "1Gi"});
    EXPECT_EQ(over_limit.exit_code, 1);
    EXPECT_NE(over_limit.out.find("is 2147483648 bytes, over the limit of 1073741824 bytes"),
              std::string::npos)
        << over_limit.out;
    EXPECT_LT(over_limit.max_rss_kib, baseline.max_rss_kib + 64 * 1024);
    const ChildRun bad_limit = add({liar.string()}, {"--max-file-bytes", "lots"});
    EXPECT_EQ(bad_limit.exit_code, 1);
    EXPECT_NE(bad_limit.err.find("invalid size 'lots'"), std::string::npos) << bad_limit.err;
}

// pmc add --root R named a file outside R by its stem without a word (issue #18, defect 8).
TEST_F(HostileFiles, AFileOutsideTheRootIsRefusedSayingSo) {
    const fs::path inside = mesh_file("root/statues/lion.off");
    const fs::path outside = mesh_file("elsewhere/lion.off");
    const ChildRun run =
        add({inside.string(), outside.string()}, {"--root", (temp_path() / "root").string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.out.find("archived  statues/lion"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("is not below the root"), std::string::npos) << run.out;
    const ChildRun list = pmc({"list", "--db", db().string()});
    EXPECT_EQ(list.out.find("\nlion "), std::string::npos) << list.out;
}

// A newline in a file name forged log lines and broke pmc list's table; names such as ".."
// were accepted (issue #18, defects 6 and 8).
TEST_F(HostileFiles, NamesWithANewlineOrDotsAreRefusedAndShownEscaped) {
    const fs::path newline = mesh_file("bad\nname.obj");
    const fs::path dots = mesh_file("...obj");
    const ChildRun run = add({newline.string(), dots.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.out.find("bad\\nname"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("has an empty, '.' or '..' component"), std::string::npos) << run.out;
    // One output line per file: the newline did not reach the output.
    EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 2) << run.out;
}

// A catalog an older pmc wrote may hold such a name: pmc list shows it escaped, one line each.
TEST_F(HostileFiles, PmcListShowsAStoredNameWithANewlineEscapedOnOneLine) {
    ASSERT_EQ(add({mesh_file("tet.off").string()}).exit_code, 0);
    sqlite3* handle = nullptr;
    ASSERT_EQ(sqlite3_open(db().c_str(), &handle), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(handle,
                           "UPDATE meshes SET name = 'forged' || char(10) || '[info] archived x', "
                           "error = 'e' || char(27) || '[2J'",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(handle);
    const ChildRun list = pmc({"list", "--db", db().string()});
    ASSERT_EQ(list.exit_code, 0) << list.err;
    EXPECT_NE(list.out.find("forged\\n[info] archived x"), std::string::npos) << list.out;
    EXPECT_EQ(std::count(list.out.begin(), list.out.end(), '\n'), 2) << list.out;  // head, row
    const ChildRun show = pmc({"show", "forged\n[info] archived x", "--db", db().string()});
    ASSERT_EQ(show.exit_code, 0) << show.err;
    EXPECT_EQ(show.out.find('\x1b'), std::string::npos) << show.out;
}

// A nearly full disk was reported as SQLite's "disk I/O error" (issue #18, defect 7). pmc add
// into a full file system says "No space left on device", leaves the archive as it was, and
// works once there is room again.
TEST_F(HostileFiles, AFullDiskSaysNoSpaceLeftAndRecovers) {
    std::string why;
    auto disk = TmpfsMount::mount(temp_path() / "disk", 2 << 20, why);
    if (!disk)
        GTEST_SKIP() << "no small file system to fill: " << why;
    const std::string catalog = (disk->path() / "catalog.sqlite").string();
    const fs::path first = mesh_file("first.off");
    ChildRun run = pmc({"add", "--no-draco-baseline", "--db", catalog, first.string()});
    ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
    const fs::path filler = disk->fill("filler");
    const fs::path big = temp_path() / "big.off";
    ASSERT_TRUE(io::write_mesh_file(io::synthetic::quad_torus(200, 100), big).ok());
    run = pmc({"add", "--no-draco-baseline", "--db", catalog, big.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE((run.out + run.err).find("No space left on device"), std::string::npos)
        << run.out << run.err;
    EXPECT_EQ((run.out + run.err).find("disk I/O error:"), std::string::npos);
    fs::remove(filler);
    run = pmc({"add", "--no-draco-baseline", "--db", catalog, big.string()});
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    run = pmc({"list", "--db", catalog});
    EXPECT_NE(run.out.find("first"), std::string::npos);
    EXPECT_NE(run.out.find("big"), std::string::npos);
}

}  // namespace
}  // namespace pmc::test
