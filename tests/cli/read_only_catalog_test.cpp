// The readers (pmc-get, pmc list, pmc show) open the catalog read-only. They used to open it
// read-write and switch it to WAL mode, so they failed for a user who may only read it and on a
// read-only mount (issue #18, defect 2). Here the real binaries read an archive that `pmc add`
// wrote, as the user nobody and on a read-only tmpfs, and must change nothing.

#include <sys/stat.h>

#include <filesystem>
#include <map>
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

// size and mtime of each file of a directory, except the WAL index (-shm), which a reader's
// read marks live in by design.
std::map<std::string, std::string> files_of(const fs::path& directory) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(directory)) {
        const std::string name = entry.path().lexically_relative(directory).string();
        if (name.ends_with("-shm"))
            continue;
        struct stat info {};
        ::lstat(entry.path().c_str(), &info);
        files[name] = std::to_string(info.st_size) + " " + std::to_string(info.st_mtim.tv_sec) +
                      "." + std::to_string(info.st_mtim.tv_nsec);
    }
    return files;
}

class ReadOnlyCatalog : public TempDirTest {
  protected:
    // `pmc add` of two meshes into <base>/state, as the current user (with `options`).
    void make_archive(const fs::path& base, const ChildOptions& options = {}) {
        fs::create_directories(base / "meshes");
        ASSERT_TRUE(
            io::write_mesh_file(io::synthetic::quad_torus(16, 10), base / "meshes" / "torus.off")
                .ok());
        ASSERT_TRUE(
            io::write_mesh_file(io::synthetic::triangle_sphere(2), base / "meshes" / "ball.obj")
                .ok());
        const ChildRun added = run_child(
            {binary("cli/pmc"), "add", "--no-draco-baseline", "--db", db(base).string(),
             (base / "meshes" / "torus.off").string(), (base / "meshes" / "ball.obj").string()},
            options);
        ASSERT_EQ(added.exit_code, 0) << added.out << added.err;
    }
    static fs::path db(const fs::path& base) { return base / "state" / "catalog.sqlite"; }

    // pmc list, pmc show and pmc-get (to a file the reader may write), each as `options` says.
    void expect_readers_work(const fs::path& base, const fs::path& output_dir,
                             const ChildOptions& options) {
        const std::string catalog = db(base).string();
        const ChildRun list = run_child({binary("cli/pmc"), "list", "--db", catalog}, options);
        EXPECT_EQ(list.exit_code, 0) << list.err;
        EXPECT_NE(list.out.find("torus"), std::string::npos) << list.out;
        EXPECT_NE(list.out.find("ball"), std::string::npos) << list.out;
        const ChildRun show =
            run_child({binary("cli/pmc"), "show", "torus", "--db", catalog}, options);
        EXPECT_EQ(show.exit_code, 0) << show.err;
        EXPECT_NE(show.out.find("LOD"), std::string::npos) << show.out;
        const fs::path out = output_dir / "ball.off";
        const ChildRun get = run_child(
            {binary("cli/pmc-get"), "ball", "--db", catalog, "-o", out.string()}, options);
        EXPECT_EQ(get.exit_code, 0) << get.err;
        const Result<Mesh> mesh = io::read_mesh_file(out);
        ASSERT_TRUE(mesh.ok()) << mesh.error().message;
        EXPECT_EQ(mesh->face_count(), io::synthetic::triangle_sphere(2).face_count());
    }
};

TEST_F(ReadOnlyCatalog, AUserWhoMayOnlyReadItCanListShowAndFetch) {
    if (!can_switch_user())
        GTEST_SKIP() << "running a reader as another user needs root";
    // The temporary directory is 0700; the archive must be reachable by others, as the unit's
    // state directory is for its group.
    fs::permissions(temp_path(), fs::perms(0755));
    make_archive(temp_path());
    const fs::path outputs = temp_path() / "outputs";
    fs::create_directories(outputs);
    ::chown(outputs.c_str(), k_nobody, k_nogroup);
    const auto before = files_of(temp_path() / "state");
    ChildOptions as_nobody;
    as_nobody.user = k_nobody;
    expect_readers_work(temp_path(), outputs, as_nobody);
    EXPECT_EQ(files_of(temp_path() / "state"), before) << "a reader changed the archive";
}

// The shipped unit writes with UMask=0027 into a 0750 state directory owned by its group: the
// group's members can read the archive, others cannot.
TEST_F(ReadOnlyCatalog, TheUnitsUmaskLetsItsGroupReadAndNobodyElse) {
    if (!can_switch_user())
        GTEST_SKIP() << "running a reader as another user needs root";
    constexpr gid_t k_archive_group = 54321;  // need not be named in /etc/group
    fs::permissions(temp_path(), fs::perms(0755));
    ChildOptions unit_umask;
    unit_umask.umask = 0027;
    make_archive(temp_path(), unit_umask);
    for (const auto& entry : fs::recursive_directory_iterator(temp_path() / "state")) {
        EXPECT_EQ(static_cast<int>(entry.symlink_status().permissions() & fs::perms::others_all), 0)
            << entry.path() << " is open to others";
        ASSERT_EQ(::chown(entry.path().c_str(), 0, k_archive_group), 0);
    }
    ASSERT_EQ(::chown((temp_path() / "state").c_str(), 0, k_archive_group), 0);
    const fs::path outputs = temp_path() / "outputs";
    fs::create_directories(outputs);
    ::chown(outputs.c_str(), k_nobody, k_nogroup);
    ChildOptions member;
    member.user = k_nobody;
    member.group = k_archive_group;
    expect_readers_work(temp_path(), outputs, member);
    ChildOptions stranger;
    stranger.user = k_nobody;
    const ChildRun list =
        run_child({binary("cli/pmc"), "list", "--db", db(temp_path()).string()}, stranger);
    EXPECT_EQ(list.exit_code, 1) << list.out;
    EXPECT_NE(list.err.find("Permission denied"), std::string::npos) << list.err;
}

TEST_F(ReadOnlyCatalog, ReadersWorkOnAReadOnlyMount) {
    std::string why;
    auto disk = TmpfsMount::mount(temp_path() / "disk", 64 << 20, why);
    if (!disk)
        GTEST_SKIP() << "no file system to make read-only: " << why;
    make_archive(disk->path());
    ASSERT_TRUE(disk->set_read_only(true));
    const auto before = files_of(disk->path() / "state");
    expect_readers_work(disk->path(), temp_path(), {});
    EXPECT_EQ(files_of(disk->path() / "state"), before);
}

// A catalog last closed by a pmc that did not keep its -wal and -shm files, on a read-only
// mount: nothing can create them, so it is opened immutable.
TEST_F(ReadOnlyCatalog, AReadOnlyMountWithoutTheWalFilesIsOpenedImmutable) {
    std::string why;
    auto disk = TmpfsMount::mount(temp_path() / "disk", 64 << 20, why);
    if (!disk)
        GTEST_SKIP() << "no file system to make read-only: " << why;
    make_archive(disk->path());
    // Every writer has closed: the WAL is checkpointed into the database.
    fs::remove(db(disk->path()).string() + "-wal");
    fs::remove(db(disk->path()).string() + "-shm");
    ASSERT_TRUE(disk->set_read_only(true));
    expect_readers_work(disk->path(), temp_path(), {});
}

}  // namespace
}  // namespace pmc::test
