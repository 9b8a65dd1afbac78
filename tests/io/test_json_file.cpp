// Reading JSON files with usable errors; atomic writes.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/io/json_file.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "brisance-io-XXXXXX").string();
    path_ = ::mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(JsonFile, ReadsValidFile) {
  TempDir dir;
  write_text(dir.path() / "a.json", R"({"seed": 4})");
  EXPECT_EQ(read_json_file(dir.path() / "a.json")["seed"], 4);
}

TEST(JsonFile, MissingFileNamesThePath) {
  TempDir dir;
  const fs::path p = dir.path() / "nope.json";
  try {
    read_json_file(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), p.string());
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST(JsonFile, MalformedGivesLineAndColumn) {
  TempDir dir;
  const fs::path p = dir.path() / "bad.json";
  write_text(p, "{\n  \"seed\": 1,\n  \"name\": oops\n}\n");
  try {
    read_json_file(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), p.string());
    const std::string m = e.what();
    EXPECT_NE(m.find("malformed JSON at line 3, column"), std::string::npos) << m;
  }
}

TEST(JsonFile, EmptyFileIsMalformed) {
  TempDir dir;
  write_text(dir.path() / "empty.json", "");
  EXPECT_THROW(read_json_file(dir.path() / "empty.json"), InputError);
}

TEST(JsonFile, DirectoryIsNotAFile) {
  TempDir dir;
  EXPECT_THROW(read_json_file(dir.path()), InputError);
}

TEST(JsonFile, AtomicWriteCreatesDirectoriesAndLeavesNoTemporary) {
  TempDir dir;
  const fs::path p = dir.path() / "sub" / "deeper" / "result.json";
  write_json_file_atomic(p, {{"a", 1}});
  EXPECT_EQ(nlohmann::json::parse(read_text(p))["a"], 1);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(p.parent_path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(JsonFile, AtomicWriteReplacesWholeFile) {
  TempDir dir;
  const fs::path p = dir.path() / "r.json";
  write_text(p, std::string(10000, 'x'));
  write_file_atomic(p, "short");
  EXPECT_EQ(read_text(p), "short");
}

TEST(JsonFile, FailedWriteKeepsTheOldTargetAndCleansUp) {
  TempDir dir;
  // rename() over a non-empty directory fails: the target must stay as it was.
  const fs::path target = dir.path() / "result.json";
  fs::create_directories(target);
  write_text(target / "keep", "old");
  EXPECT_THROW(write_file_atomic(target, "new"), InputError);
  EXPECT_EQ(read_text(target / "keep"), "old");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1) << "temporary file left behind";
}

TEST(JsonFile, UnwritableLocationIsAnInputError) {
  TempDir dir;
  write_text(dir.path() / "file", "x");
  EXPECT_THROW(write_file_atomic(dir.path() / "file" / "result.json", "{}"), InputError);
}

TEST(JsonFile, InvalidUtf8IsReplacedNotFatal) {
  TempDir dir;
  const fs::path p = dir.path() / "r.json";
  write_json_file_atomic(p, {{"name", std::string("bad \xff byte")}});
  EXPECT_NO_THROW(nlohmann::json::parse(read_text(p)));
}

}  // namespace
}  // namespace brisance
