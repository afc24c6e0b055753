#include "pebblepack/io/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace pebblepack::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, WritesTheContentAndLeavesNoTemporary) {
  test::TempDir dir;
  write_file_atomically(dir / "a.txt", [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(test::read_text(dir / "a.txt"), "hello\n");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, ReplacesAnExistingFile) {
  test::TempDir dir;
  dir.write("a.txt", "old");
  write_file_atomically(dir / "a.txt", [](std::ostream& out) { out << "new"; });
  EXPECT_EQ(test::read_text(dir / "a.txt"), "new");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, FailingWriterLeavesNothingBehind) {
  test::TempDir dir;
  const auto fail = [](std::ostream& out) {
    out << "partial";
    throw std::runtime_error("boom");
  };
  EXPECT_THROW(write_file_atomically(dir / "a.txt", fail), std::runtime_error);
  EXPECT_TRUE(entries(dir.path()).empty());

  dir.write("b.txt", "keep");
  EXPECT_THROW(write_file_atomically(dir / "b.txt", fail), std::runtime_error);
  EXPECT_EQ(test::read_text(dir / "b.txt"), "keep");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"b.txt"});
}

TEST(AtomicFile, SetIsAllOrNothing) {
  test::TempDir dir;
  {
    AtomicFileSet files;
    files.add(dir / "a.txt", [](std::ostream& out) { out << "a"; });
    files.add(dir / "b.txt", [](std::ostream& out) { out << "b"; });
    EXPECT_EQ(entries(dir.path()).size(), 2u);  // the two temporaries
    for (const auto& name : entries(dir.path())) EXPECT_EQ(name.front(), '.');
  }
  EXPECT_TRUE(entries(dir.path()).empty());

  {
    AtomicFileSet files;
    files.add(dir / "a.txt", [](std::ostream& out) { out << "a"; });
    EXPECT_THROW(files.add(dir / "b.txt", [](std::ostream&) { throw std::runtime_error("x"); }),
                 std::runtime_error);
  }
  EXPECT_TRUE(entries(dir.path()).empty());

  AtomicFileSet files;
  files.add(dir / "a.txt", [](std::ostream& out) { out << "a"; });
  files.add(dir / "b.txt", [](std::ostream& out) { out << "b"; });
  files.commit();
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"a.txt", "b.txt"}));
  EXPECT_EQ(test::read_text(dir / "b.txt"), "b");
}

TEST(AtomicFile, CommitFailureUndoesEarlierRenames) {
  test::TempDir dir;
  fs::create_directory(dir / "b.txt");  // a non-empty folder in the way of the second rename
  dir.write("b.txt/inside", "x");
  AtomicFileSet files;
  files.add(dir / "a.txt", [](std::ostream& out) { out << "a"; });
  files.add(dir / "b.txt", [](std::ostream& out) { out << "b"; });
  EXPECT_THROW(files.commit(), fs::filesystem_error);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"b.txt"});
}

TEST(AtomicFile, MissingFolderIsAFilesystemError) {
  test::TempDir dir;
  EXPECT_THROW(write_file_atomically(dir / "no" / "a.txt", [](std::ostream&) {}),
               fs::filesystem_error);
}

TEST(OutputDirectory, CreatesMissingFoldersAndRemovesThemWhenEmpty) {
  test::TempDir dir;
  const OutputDirectory out = prepare_output_directory(dir / "a" / "b" / "c");
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b" / "c"));
  EXPECT_TRUE(fs::is_empty(dir / "a" / "b" / "c"));  // the probe file is gone
  EXPECT_EQ(out.created,
            (std::vector<fs::path>{dir / "a" / "b" / "c", dir / "a" / "b", dir / "a"}));
  remove_created_directories(out);
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(OutputDirectory, KeepsFoldersThatAreNotEmpty) {
  test::TempDir dir;
  const OutputDirectory out = prepare_output_directory(dir / "a" / "b");
  dir.write("a/b/result.csv", "x");
  remove_created_directories(out);
  EXPECT_TRUE(fs::exists(dir / "a" / "b" / "result.csv"));
}

TEST(OutputDirectory, ExistingFolderIsNotRecordedAsCreated) {
  test::TempDir dir;
  const OutputDirectory out = prepare_output_directory(dir.path());
  EXPECT_TRUE(out.created.empty());
  remove_created_directories(out);
  EXPECT_TRUE(fs::exists(dir.path()));
  const OutputDirectory slash = prepare_output_directory(dir.path().string() + "/x/");
  EXPECT_EQ(slash.created, std::vector<fs::path>{dir / "x"});
}

TEST(OutputDirectory, PathUnderARegularFileCannotBeWritten) {
  test::TempDir dir;
  const auto file = dir.write("f.txt", "x");
  try {
    prepare_output_directory(file / "out");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "output.directory '" + (file / "out").string() + "': cannot write (Not a directory)");
  }
  try {
    prepare_output_directory(file);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write (not a directory)"));
  }
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"f.txt"});
}

TEST(OutputDirectory, ProcCannotBeWritten) {
  if (!fs::exists("/proc/self")) GTEST_SKIP() << "/proc not mounted";
  EXPECT_THROW(prepare_output_directory("/proc/pebblepack-test/out"), std::invalid_argument);
  EXPECT_FALSE(fs::exists("/proc/pebblepack-test"));
}

}  // namespace
}  // namespace pebblepack::io
