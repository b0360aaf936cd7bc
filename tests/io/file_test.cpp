// The file layer (pmc/io/file.hpp): what every reader and writer of pmc relies on. Each test
// here is one a defect of issue #18 would have failed: a FIFO that blocked an open for good, a
// symbolic link followed (also when renamed in between two looks), a path that climbed out of
// its root, a file read whole before its size was checked, a write whose rename was not made
// durable, a full disk that said "I/O error".
#include "pmc/io/file.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <future>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "pmc/io/mesh_file.hpp"
#include "pmc/io/printable.hpp"
#include "temp_dir.hpp"
#include "tmpfs_mount.hpp"

namespace pmc::io {
namespace {

namespace fs = std::filesystem;

using namespace std::chrono_literals;
using AtomicWrite = pmc::test::TempDirTest;
using OpenFile = pmc::test::TempDirTest;
using BoundedRead = pmc::test::TempDirTest;

std::size_t entries(const fs::path& directory) {
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(directory))
        ++count;
    return count;
}

TEST_F(AtomicWrite, WritesTheBytesAndLeavesNoTemporary) {
    const fs::path path = temp_dir().file("out.pmc");
    ASSERT_TRUE(write_file_atomically(path, std::string_view("hello\0world", 11)).ok());
    EXPECT_EQ(temp_dir().read_file("out.pmc"), std::string("hello\0world", 11));
    EXPECT_EQ(entries(temp_path()), 1u);
}

TEST_F(AtomicWrite, ReplacesAnExistingFile) {
    temp_dir().write_file("out.pmc", "old contents that are longer");
    const fs::path path = temp_dir().file("out.pmc");
    ASSERT_TRUE(write_file_atomically(path, std::string_view("new")).ok());
    EXPECT_EQ(temp_dir().read_file("out.pmc"), "new");
    EXPECT_EQ(entries(temp_path()), 1u);
}

TEST_F(AtomicWrite, FailureNamesThePathAndLeavesNothing) {
    const fs::path path = temp_dir().file("missing-directory") / "out.pmc";
    const Status status = write_file_atomically(path, std::string_view("x"));
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(status.error().code, ErrorCode::not_found);
    EXPECT_NE(status.error().message.find(path.string()), std::string::npos)
        << status.error().message;
    EXPECT_EQ(entries(temp_path()), 0u);
}

TEST_F(AtomicWrite, RenameOntoADirectoryFailsAndCleansUp) {
    fs::create_directory(temp_dir().file("taken"));
    fs::create_directory(temp_dir().file("taken") / "inside");
    const Status status = write_file_atomically(temp_dir().file("taken"), std::string_view("x"));
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(entries(temp_path()), 1u);  // only the directory
}

// Runs `action` on another thread; fails (instead of hanging the suite) when it does not
// finish within `limit`, then `unblock` lets it finish.
bool finishes_within(const std::function<void()>& action, std::chrono::milliseconds limit,
                     const std::function<void()>& unblock) {
    std::future<void> done = std::async(std::launch::async, action);
    if (done.wait_for(limit) == std::future_status::ready)
        return true;
    unblock();
    done.wait();
    return false;
}

// Opening a FIFO for reading blocks until a writer comes: the daemon's workers waited there for
// good (issue #18, defect 1).
TEST_F(OpenFile, AFifoIsRefusedAtOnceNotWaitedOn) {
    const fs::path fifo = temp_dir().file("trap.obj");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    const auto unblock = [&] {
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0)
            ::close(fd);
    };
    Result<InputFile> opened = make_error(ErrorCode::internal, "not run");
    EXPECT_TRUE(finishes_within([&] { opened = InputFile::open(fifo); }, 5s, unblock));
    ASSERT_FALSE(opened.ok());
    EXPECT_EQ(opened.error().code, ErrorCode::io_error);
    EXPECT_NE(opened.error().message.find("is not a regular file: it is a FIFO"), std::string::npos)
        << opened.error().message;
    Result<Mesh> mesh = make_error(ErrorCode::internal, "not run");
    EXPECT_TRUE(finishes_within([&] { mesh = read_mesh_file(fifo); }, 5s, unblock));
    EXPECT_FALSE(mesh.ok());
    // Directories and devices are refused the same way.
    EXPECT_FALSE(InputFile::open(temp_path()).ok());
    EXPECT_NE(InputFile::open("/dev/null").error().message.find("it is a device"),
              std::string::npos);
}

TEST_F(OpenFile, ASymbolicLinkIsNotFollowedUnlessAsked) {
    const fs::path target = temp_dir().write_file("real.off", "contents");
    const fs::path link = temp_dir().file("link.off");
    fs::create_symlink(target, link);
    const Result<InputFile> refused = InputFile::open(link);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("symbolic link"), std::string::npos)
        << refused.error().message;
    OpenOptions follow;
    follow.links = Links::follow;
    const Result<InputFile> followed = InputFile::open(link, follow);
    ASSERT_TRUE(followed.ok()) << followed.error().message;
    EXPECT_EQ(followed->info().size, 8u);
    // A link to a FIFO, followed, is still not waited on.
    const fs::path fifo = temp_dir().file("fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    fs::create_symlink(fifo, temp_dir().file("to-fifo"));
    EXPECT_FALSE(InputFile::open(temp_dir().file("to-fifo"), follow).ok());
}

// Beneath a root, no component of the path may be a link, "." or "..": a watched tree cannot
// lead the reader out of itself.
TEST_F(OpenFile, BeneathARootNoLinkOrDotDotLeadsOut) {
    const fs::path root = temp_dir().file("root");
    const fs::path outside = temp_dir().file("outside");
    fs::create_directories(root / "sub");
    fs::create_directories(outside);
    temp_dir().write_file("outside/secret.off", "secret");
    temp_dir().write_file("root/sub/inside.off", "inside");
    fs::create_directory_symlink(outside, root / "escape");
    OpenOptions beneath;
    beneath.beneath = root;
    ASSERT_TRUE(InputFile::open(root / "sub" / "inside.off", beneath).ok());
    for (const fs::path& path :
         {root / "escape" / "secret.off", root / ".." / "outside" / "secret.off",
          outside / "secret.off", root / "sub" / ".." / ".." / "outside" / "secret.off"}) {
        const Result<InputFile> opened = InputFile::open(path, beneath);
        EXPECT_FALSE(opened.ok()) << path;
    }
    const Result<InputFile> through_link = InputFile::open(root / "escape" / "secret.off", beneath);
    EXPECT_NE(through_link.error().message.find("is not a directory: it is a symbolic link"),
              std::string::npos)
        << through_link.error().message;
    // A ".." that stays inside is normalized away, not followed.
    EXPECT_TRUE(InputFile::open(root / "sub" / ".." / "sub" / "inside.off", beneath).ok());
}

// "Symlinks are not followed" was an lstat before a plain open: a link renamed over the file
// in between was followed (issue #18, defect 3). Here a thread keeps swapping a link to a file
// outside the root and a regular file over one name while the file is opened again and again:
// the outside file's bytes must never be read, and no open may block on the FIFO swapped in too.
TEST_F(OpenFile, ALinkOrFifoRenamedOverTheFileMeanwhileIsNeverFollowedOrWaitedOn) {
    const fs::path root = temp_dir().file("root");
    fs::create_directories(root);
    const std::string secret = temp_dir().write_file("secret.off", "SECRET").string();
    const fs::path target = root / "mesh.off";
    std::atomic<bool> stop{false};
    std::thread swapper([&] {
        for (int i = 0; !stop; ++i) {
            const fs::path staged = root / (".staged" + std::to_string(i));
            if (i % 4 == 0) {
                ::symlink(secret.c_str(), staged.c_str());
            } else if (i % 4 == 1) {
                ::mkfifo(staged.c_str(), 0644);
            } else {
                temp_dir().write_file(staged.lexically_relative(temp_path()).string(), "inside");
            }
            ::rename(staged.c_str(), target.c_str());
            std::this_thread::sleep_for(50us);
        }
    });
    OpenOptions beneath;
    beneath.beneath = root;
    int regular = 0, refused = 0;
    const bool finished = finishes_within(
        [&] {
            for (int i = 0; i < 3000; ++i) {
                const Result<FileBytes> bytes = read_file(target, 1024, beneath);
                if (!bytes.ok()) {
                    ++refused;
                    continue;
                }
                ++regular;
                EXPECT_EQ(bytes->view(), "inside");
            }
        },
        60s, [&] {});
    stop = true;
    swapper.join();
    EXPECT_TRUE(finished);
    EXPECT_GT(regular, 0);
    EXPECT_GT(refused, 0);
}

// Messages name the file as it is; printable() shows them on one line.
TEST_F(OpenFile, ErrorsNameTheFileAndPrintOnOneLine) {
    const fs::path missing = temp_dir().file("line\nbreak.off");
    const Result<InputFile> opened = InputFile::open(missing);
    ASSERT_FALSE(opened.ok());
    EXPECT_EQ(opened.error().code, ErrorCode::not_found);
    EXPECT_NE(opened.error().message.find(missing.string()), std::string::npos);
    const std::string shown = printable(opened.error().message);
    EXPECT_EQ(shown.find('\n'), std::string::npos) << shown;
    EXPECT_NE(shown.find("line\\nbreak.off"), std::string::npos) << shown;
}

// The peak resident memory of this process, in KiB.
long peak_rss_kib() {
    struct rusage usage {};
    ::getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

// A sparse file: `size` bytes that take no disk, `head` at the start.
fs::path sparse_file(const fs::path& path, const std::string& head, std::uint64_t size) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    EXPECT_GE(fd, 0);
    EXPECT_EQ(::write(fd, head.data(), head.size()), static_cast<ssize_t>(head.size()));
    EXPECT_EQ(::ftruncate(fd, static_cast<off_t>(size)), 0);
    ::close(fd);
    return path;
}

TEST_F(BoundedRead, AFileOverTheLimitIsRefusedUnread) {
    const fs::path big = sparse_file(temp_dir().file("big.ply"), "ply\n", std::uint64_t{3} << 30);
    const long before = peak_rss_kib();
    const auto start = std::chrono::steady_clock::now();
    const Result<FileBytes> bytes = read_file(big, std::uint64_t{1} << 30);
    ASSERT_FALSE(bytes.ok());
    EXPECT_EQ(bytes.error().code, ErrorCode::limit_exceeded);
    EXPECT_NE(bytes.error().message.find("is 3221225472 bytes, over the limit of 1073741824"),
              std::string::npos)
        << bytes.error().message;
    EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
    EXPECT_LT(peak_rss_kib() - before, 64 * 1024);
}

// A 2 GiB sparse PLY whose header claims 10^9 vertices: read whole first, it cost 2.1 GB and
// 13 s before it was refused (issue #18, defect 4). Its header is checked against its size
// after the first 64 KiB.
TEST_F(BoundedRead, AHeaderClaimingMoreThanTheFileHoldsIsRefusedAfterItsHead) {
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
        "property float x\nproperty float y\nproperty float z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n";
    const fs::path ply = sparse_file(temp_dir().file("liar.ply"), header, std::uint64_t{2} << 30);
    const std::string off_header = "OFF\n1000000000 1 0\n";
    const fs::path off =
        sparse_file(temp_dir().file("liar.off"), off_header, std::uint64_t{2} << 30);
    const long before = peak_rss_kib();
    const auto start = std::chrono::steady_clock::now();
    ReadMeshOptions options;
    options.max_bytes = std::uint64_t{4} << 30;  // the limit is not what refuses them
    const Result<Mesh> from_ply = read_mesh_file(ply, options);
    ASSERT_FALSE(from_ply.ok());
    EXPECT_EQ(from_ply.error().code, ErrorCode::parse_error);
    EXPECT_NE(from_ply.error().message.find("1000000000 'vertex' records"), std::string::npos)
        << from_ply.error().message;
    const Result<Mesh> from_off = read_mesh_file(off, options);
    ASSERT_FALSE(from_off.ok());
    EXPECT_NE(from_off.error().message.find("header declares 1000000000 vertices"),
              std::string::npos)
        << from_off.error().message;
    EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
    EXPECT_LT(peak_rss_kib() - before, 64 * 1024);
}

TEST_F(BoundedRead, AFileThatGrowsWhileReadIsAnError) {
    const fs::path path = temp_dir().write_file("growing.off", std::string(100000, 'x'));
    const Result<InputFile> file = InputFile::open(path);
    ASSERT_TRUE(file.ok());
    temp_dir().write_file("growing.off", std::string(200000, 'y'));
    const Result<FileBytes> bytes = file->read_all(1 << 20);
    ASSERT_FALSE(bytes.ok());
    EXPECT_NE(bytes.error().message.find("changed size"), std::string::npos);
}

TEST_F(BoundedRead, TheHeadCheckSeesTheHeadAndTheSize) {
    const fs::path path = temp_dir().write_file("f.bin", std::string(100000, 'a'));
    std::uint64_t seen_size = 0;
    std::size_t seen_head = 0;
    const Result<InputFile> file = InputFile::open(path);
    ASSERT_TRUE(file.ok());
    const Result<FileBytes> bytes =
        file->read_all(1 << 20, [&](std::string_view head, std::uint64_t size) -> Status {
            seen_head = head.size();
            seen_size = size;
            return make_error(ErrorCode::parse_error, "no");
        });
    EXPECT_FALSE(bytes.ok());
    EXPECT_EQ(seen_head, k_head_bytes);
    EXPECT_EQ(seen_size, 100000u);
}

TEST(PathWithin, IsLexicalAndCannotClimbOut) {
    EXPECT_TRUE(is_within("/a/b/c.obj", "/a"));
    EXPECT_TRUE(is_within("/a/b/c.obj", "/a/"));
    EXPECT_TRUE(is_within("/a", "/a"));
    EXPECT_FALSE(is_within("/ab/c.obj", "/a"));
    EXPECT_FALSE(is_within("/a/../b/c.obj", "/a"));
    EXPECT_FALSE(is_within("/b", "/a"));
    EXPECT_EQ(relative_within("/a/b/c.obj", "/a"), fs::path("b/c.obj"));
    EXPECT_EQ(relative_within("/a/b/./c.obj", "/a/"), fs::path("b/c.obj"));
    EXPECT_FALSE(relative_within("/a", "/a").has_value());
    EXPECT_FALSE(relative_within("/a/../c.obj", "/a").has_value());
}

TEST(Printable, EscapesControlsInvalidUtf8AndBackslashesOnly) {
    EXPECT_EQ(printable("statues/lion"), "statues/lion");
    EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82"),
              "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82");
    EXPECT_EQ(printable("a\nb\tc\rd"), "a\\nb\\tc\\rd");
    EXPECT_EQ(printable("\x1b[31mred"), "\\x1b[31mred");
    EXPECT_EQ(printable("back\\slash"), "back\\\\slash");
    EXPECT_EQ(printable("bad\xff\xc3"), "bad\\xff\\xc3");
    EXPECT_EQ(printable("c1\xc2\x85"), "c1\\xc2\\x85");              // NEL, a C1 control
    EXPECT_EQ(printable("over\xc0\xaflong"), "over\\xc0\\xaflong");  // overlong '/'
    EXPECT_EQ(printable(std::string("nul\0x", 5)), "nul\\x00x");
    EXPECT_FALSE(has_control_characters("caf\xc3\xa9"));
    EXPECT_TRUE(has_control_characters("a\nb"));
    EXPECT_TRUE(has_control_characters("\xff"));
}

TEST_F(AtomicWrite, TemporaryNamesAreRecognizedAndNoneIsLeft) {
    const fs::path path = temp_dir().file("0123.pmc");
    AtomicWriteOptions options;
    std::string temporary;
    options.before_rename = [&](const fs::path& t) -> Status {
        temporary = t.filename().string();
        return {};
    };
    ASSERT_TRUE(write_file_atomically(path, std::string_view("x"), options).ok());
    EXPECT_TRUE(is_temporary_name(temporary)) << temporary;
    EXPECT_FALSE(is_temporary_name("0123.pmc"));
    EXPECT_FALSE(is_temporary_name(".hidden"));
    EXPECT_EQ(entries(temp_path()), 1u);
}

// A full disk used to be SQLite's "disk I/O error"; the file layer's own writes say "No space
// left on device" with ErrorCode::no_space, and leave neither a partial target nor a temporary.
TEST_F(AtomicWrite, AFullDiskSaysNoSpaceAndLeavesTheTargetAsItWas) {
    std::string why;
    auto disk = test::TmpfsMount::mount(temp_dir().file("small"), 256 * 1024, why);
    if (!disk)
        GTEST_SKIP() << "no small file system to fill: " << why;
    const fs::path target = disk->path() / "out.pmc";
    ASSERT_TRUE(write_file_atomically(target, std::string_view("old")).ok());
    const fs::path filler = disk->fill("filler");
    const Status status = write_file_atomically(target, std::string(64 * 1024, 'n'));
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(status.error().code, ErrorCode::no_space);
    EXPECT_NE(status.error().message.find("No space left on device"), std::string::npos)
        << status.error().message;
    EXPECT_EQ(read_file(target)->view(), "old");
    EXPECT_EQ(entries(disk->path()), 2u);  // out.pmc and the filler, no temporary
    fs::remove(filler);
    EXPECT_TRUE(write_file_atomically(target, std::string(64 * 1024, 'n')).ok());
}

}  // namespace
}  // namespace pmc::io
