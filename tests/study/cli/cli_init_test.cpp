// `heritage study init` end to end through the real executable: exit codes,
// the one-line error naming file and field, and that nothing is created on
// bad input.
#include <nlohmann/json.hpp>

#include <fstream>

#include "tests/support/fixture.hpp"

namespace heritage {
namespace {

class CliInitTest : public testing::HeritageTest {
 protected:
  std::string heritage() { return testing::heritage_bin().string(); }
};

TEST_F(CliInitTest, HelpListsSubcommands) {
  auto r = testing::run_command(heritage() + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("study"), std::string::npos);
  auto sub = testing::run_command(heritage() + " study init --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.output.find("--protocol"), std::string::npos);
}

TEST_F(CliInitTest, UnknownFlagIsExit2) {
  auto r = testing::run_command(heritage() + " study init --protocl x");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(CliInitTest, GoodProtocolCreatesTheDatabase) {
  const auto db = scratch() / "s.db";
  auto r = testing::run_command(heritage() + " study init --protocol " +
                                (testing::source_dir() / "protocols/paper-replication.json").string() + " --db " +
                                db.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(db));
  EXPECT_NE(r.output.find("passivity control"), std::string::npos) << r.output;
  // A second init on the same file is refused and the file survives.
  auto again = testing::run_command(heritage() + " study init --protocol " +
                                    (testing::source_dir() / "protocols/paper-replication.json").string() + " --db " +
                                    db.string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("already exists"), std::string::npos);
}

TEST_F(CliInitTest, BadProtocolExits2NamesTheFieldAndCreatesNothing) {
  std::ifstream in(testing::source_dir() / "protocols/paper-replication.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["design"]["stratification"]["block_sizes"][0] = 3;
  // Keep scene paths valid by writing the bad protocol next to the real one's scenes.
  for (auto& t : j["tasks"]) t["scene"] = (testing::source_dir() / "protocols" / t["scene"].get<std::string>()).string();
  const auto bad = scratch() / "bad.json";
  std::ofstream(bad) << j.dump(2);
  const auto db = scratch() / "never.db";
  auto r = testing::run_command(heritage() + " study init --protocol " + bad.string() + " --db " + db.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(bad.string() + ":/design/stratification/block_sizes/0: "), std::string::npos) << r.output;
  // One line of output, and no file of any kind.
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(db));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(scratch())) files += e.path() != bad;
  EXPECT_EQ(files, 0);
}

}  // namespace
}  // namespace heritage
