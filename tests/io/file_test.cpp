#include "pmc/io/file.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace pmc::io {
namespace {

namespace fs = std::filesystem;

using AtomicWrite = pmc::test::TempDirTest;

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

}  // namespace
}  // namespace pmc::io
