// A man page per subcommand (issue 29, CLI habits): voxel-render(1), voxel-ingest(1), ...,
// made by help2man from `voxel SUB --help` beside the binary. Each page is that subcommand's: its
// NAME line names it and every flag its --help lists is on it.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "support/run_command.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// help2man escapes every '-' of a flag: --north-arrow is \-\-north\-arrow on the page.
std::string roff(const std::string& flag) {
  std::string out;
  for (char c : flag) out += c == '-' ? std::string("\\-") : std::string(1, c);
  return out;
}

TEST(ManPages, EachSubcommandHasItsOwnPageWithEveryFlagOfItsHelp) {
#ifndef VOXEL_HAVE_HELP2MAN
  GTEST_SKIP() << "help2man not found at configure time: no man pages are made";
#endif
  for (const std::string sub : {"render", "info", "ingest", "flyover", "serve"}) {
    SCOPED_TRACE("voxel-" + sub + ".1");
    const std::string page = read_file(std::string(VOXEL_MAN_DIR) + "/voxel-" + sub + ".1");
    ASSERT_FALSE(page.empty()) << "no page " << VOXEL_MAN_DIR << "/voxel-" << sub << ".1";
    EXPECT_NE(page.find(".SH NAME\nvoxel \\- voxel " + sub + "\n"), std::string::npos) << page.substr(0, 300);
    const auto [code, help] = voxel::test::run_command(std::string(VOXEL_BINARY) + " " + sub + " --help");
    ASSERT_EQ(code, 0) << help;
    std::set<std::string> flags;
    const std::regex flag("--[a-z][a-z0-9-]*[a-z0-9]");
    for (auto it = std::sregex_iterator(help.begin(), help.end(), flag); it != std::sregex_iterator(); ++it)
      flags.insert(it->str());
    EXPECT_GE(flags.size(), 3u) << help;
    for (const std::string& f : flags) EXPECT_NE(page.find(roff(f)), std::string::npos) << f << " is not on the page";
  }
  // The pages differ: render's overlay flags are not on ingest's.
  EXPECT_EQ(read_file(std::string(VOXEL_MAN_DIR) + "/voxel-ingest.1").find(roff("--north-arrow")), std::string::npos);
}

}  // namespace
