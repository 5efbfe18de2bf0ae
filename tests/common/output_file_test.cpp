// common/output_file: an output appears whole or not at all, an existing file
// is replaced only when asked, and the errors name the file and the flag.
#include "common/output_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

namespace heritage::common {
namespace {

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("heritage-output-file-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_), {}));
  }
  std::filesystem::path dir_;
};

TEST_F(OutputFileTest, WritesTheBytesAndLeavesNoTemporary) {
  const auto out = dir_ / "report.md";
  ASSERT_TRUE(write_output_file(out, "# report\n", false).ok());
  EXPECT_EQ(read(out), "# report\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, TheTemporaryIsAHiddenSiblingNamedAfterTheFile) {
  const auto tmp = temporary_sibling(dir_ / "a.csv");
  EXPECT_EQ(tmp.parent_path(), dir_);
  EXPECT_EQ(tmp.filename().string().rfind(".a.csv.writing-", 0), 0u) << tmp;
  EXPECT_EQ(temporary_sibling("b.json").parent_path(), std::filesystem::path("."));
}

TEST_F(OutputFileTest, AnExistingFileIsKeptUnlessReplaceIsAsked) {
  const auto out = dir_ / "power.json";
  ASSERT_TRUE(write_output_file(out, "old", false).ok());
  const auto refused = write_output_file(out, "new", false, "--out");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().exit_code(), 2);
  EXPECT_NE(refused.error().message().find("--out"), std::string::npos) << refused.error().message();
  EXPECT_NE(refused.error().message().find("--force"), std::string::npos) << refused.error().message();
  EXPECT_EQ(read(out), "old");
  ASSERT_TRUE(write_output_file(out, "new", true).ok());
  EXPECT_EQ(read(out), "new");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, AMissingFolderOrAFolderAsTheFileIsBadInputAndWritesNothing) {
  const auto missing = write_output_file(dir_ / "no-such" / "x.md", "x", true, "--out");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().exit_code(), 2);
  EXPECT_NE(missing.error().message().find("does not exist"), std::string::npos) << missing.error().message();
  std::filesystem::create_directories(dir_ / "sub");
  const auto folder = write_output_file(dir_ / "sub", "x", true, "--out");
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.error().exit_code(), 2);
  EXPECT_TRUE(std::filesystem::is_directory(dir_ / "sub"));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, AnUnwritableTemporaryIsAFailureNamingTheOutput) {
  const auto out = dir_ / "x.md";
  const auto st = write_temporary(dir_ / "no-such" / ".x.md.writing-1", "x", out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().exit_code(), 1);
  EXPECT_NE(st.error().message().find(out.string()), std::string::npos) << st.error().message();
  EXPECT_EQ(entries(), 0u);
}

}  // namespace
}  // namespace heritage::common
