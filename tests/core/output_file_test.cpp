// Outputs that appear whole or not at all and never destroy an input (core/output_file.hpp),
// and the limits of the text readers.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/core/output_file.hpp"
#include "run_command.hpp"

namespace nav {
namespace {
namespace fs = std::filesystem;
using test::readFile;
using test::TempDir;

/// Files in `dir` whose name holds `part`.
int filesHolding(const std::string& dir, const std::string& part) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    n += e.path().filename().string().find(part) != std::string::npos;
  }
  return n;
}

TEST(OutputFile, GivenAnExistingTargetWhenTheWriterStopsBeforeCommitThenTheTargetIsAsItWas) {
  TempDir dir;
  const std::string target = dir.write("track.csv", "old\n");
  {
    OutputFile f(target);
    f.stream() << "half of a new track";
    EXPECT_EQ(openTemporaryFileCount(), 1);
    EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 1);
  }
  EXPECT_EQ(readFile(target), "old\n");
  EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 0);
  EXPECT_EQ(openTemporaryFileCount(), 0);
}

TEST(OutputFile, GivenATargetWhenCommittedThenItHoldsTheNewTextAndNoTemporaryIsLeft) {
  TempDir dir;
  const std::string target = dir.write("track.csv", "old\n");
  OutputFile f(target);
  f.stream() << "new\n";
  f.commit();
  EXPECT_EQ(readFile(target), "new\n");
  EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 0);
}

TEST(OutputFile, GivenASymlinkPlantedAtTheOldTemporaryNameWhenWrittenThenItsTargetIsUntouched) {
  // Earlier versions wrote to "<target>.tmp<pid>": a symlink planted there was followed.
  TempDir dir;
  const std::string victim = dir.write("victim.txt", "precious\n");
  const std::string target = dir.file("track.csv");
  const std::string planted = target + ".tmp" + std::to_string(static_cast<long>(::getpid()));
  fs::create_symlink(victim, planted);
  OutputFile f(target);
  f.stream() << "track\n";
  f.commit();
  EXPECT_EQ(readFile(victim), "precious\n");
  EXPECT_EQ(readFile(target), "track\n");
  EXPECT_TRUE(fs::is_symlink(planted));
}

TEST(OutputFile, GivenATargetThatIsASymlinkWhenCommittedThenTheLinkStaysAndItsFileIsReplaced) {
  TempDir dir;
  const std::string real = dir.write("real.csv", "old\n");
  const std::string link = dir.file("link.csv");
  fs::create_symlink("real.csv", link);  // relative, as users make them
  OutputFile f(link);
  f.stream() << "new\n";
  f.commit();
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(readFile(real), "new\n");
}

TEST(OutputFile, GivenADeviceWhenWrittenThenItIsWrittenDirectlyAndStaysADevice) {
  // (Earlier versions, run as root, renamed a regular file over /dev/null.)
  ASSERT_TRUE(fs::is_character_file("/dev/null")) << "this machine's /dev/null is broken";
  OutputFile f("/dev/null");
  EXPECT_TRUE(f.streamed());
  f.stream() << "into the void\n";
  f.commit();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(OutputFile, GivenAFifoWhenWrittenThenTheReaderGetsTheTextAndItStaysAFifo) {
  TempDir dir;
  const std::string fifo = dir.file("track.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // so the writer's open returns
  ASSERT_GE(reader, 0);
  {
    OutputFile f(fifo);
    EXPECT_TRUE(f.streamed());
    f.stream() << "row 1\n";
    f.commit();
  }
  char buf[16] = {};
  EXPECT_EQ(::read(reader, buf, sizeof(buf) - 1), 6);
  EXPECT_STREQ(buf, "row 1\n");
  ::close(reader);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(OutputFile, GivenSharedAndPrivateAccessWhenCommittedThenTheModesAreUmaskedAnd0600) {
  TempDir dir;
  const mode_t mask = ::umask(022);
  {
    OutputFile a(dir.file("track.csv"));
    a.commit();
    OutputFile b(dir.file("car.state"), FileAccess::kPrivate);
    b.commit();
  }
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(dir.file("track.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  ASSERT_EQ(::stat(dir.file("car.state").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST(OutputSet, GivenTwoOutputsWhenTheSecondCannotBeCreatedThenTheFirstTargetIsUntouched) {
  TempDir dir;
  const std::string first = dir.write("track.csv", "old\n");
  {
    OutputSet set;
    set.add(first).stream() << "new\n";
    EXPECT_THROW(set.add(dir.file("no/such/folder/route.csv")), InputError);
  }
  EXPECT_EQ(readFile(first), "old\n");
  EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 0);
}

TEST(OutputSet, GivenTwoOutputsWhenCommittedThenBothHoldTheirText) {
  TempDir dir;
  OutputSet set;
  set.add(dir.file("a.csv")).stream() << "a\n";
  set.add(dir.file("b.csv")).stream() << "b\n";
  EXPECT_FALSE(fs::exists(dir.file("a.csv")));  // nothing reaches a target before commitAll
  set.commitAll();
  EXPECT_EQ(readFile(dir.file("a.csv")), "a\n");
  EXPECT_EQ(readFile(dir.file("b.csv")), "b\n");
}

TEST(OutputFile, GivenOpenTemporariesWhenASignalHandlerRemovesThemThenNoneIsLeft) {
  TempDir dir;
  OutputFile a(dir.file("a.csv")), b(dir.file("b.csv"));
  EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 2);
  EXPECT_EQ(removeTemporaryFiles(), 2);
  EXPECT_EQ(filesHolding(dir.path(), "navtmp"), 0);
}

TEST(RefuseOutputOverInput, GivenTheSameFileUnderThreeNamesWhenCheckedThenEachIsRefused) {
  TempDir dir;
  const std::string drive = dir.write("drive.csv", "time_s\n");
  fs::create_symlink(drive, dir.file("link.csv"));
  fs::create_hard_link(drive, dir.file("hard.csv"));
  for (const std::string& out :
       {drive, dir.file("link.csv"), dir.file("hard.csv"), dir.path() + "/./drive.csv"}) {
    try {
      refuseOutputOverInput({drive}, {out});
      ADD_FAILURE() << out << " was not refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("same file as the input " + drive), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(refuseOutputOverInput({}, {dir.file("hard.csv"), drive}), InputError);
  EXPECT_NO_THROW(refuseOutputOverInput({drive}, {dir.file("new.csv"), "-", "/dev/null"}));
  EXPECT_NO_THROW(refuseOutputOverInput({dir.file("missing.csv")}, {dir.file("out.csv")}));
}

TEST(LineInput, GivenALineOverOneMebibyteWhenReadThenItIsRefusedWithItsLineNumber) {
  TempDir dir;
  const std::string path = dir.write("big.csv", "time_s\n" + std::string(2u << 20, '1') + "\n");
  LineInput in(path);
  std::string line;
  ASSERT_TRUE(in.getline(line));
  EXPECT_EQ(in.lineNumber(), 1u);
  try {
    in.getline(line);
    FAIL() << "a 2 MiB line was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_LE(e.problem().size(), InputError::kMaxProblemChars);
  }
}

TEST(InputError, GivenAProblemQuotingAHugeCellWhenFormattedThenItIsCut) {
  const InputError e("d.csv", 3, "'" + std::string(100000, 'x') + "' is not a number");
  EXPECT_LE(e.problem().size(), InputError::kMaxProblemChars);
  EXPECT_NE(e.problem().find("(cut)"), std::string::npos);
}

TEST(ParseInt64, GivenIdsWhenParsedThenTheyAreExactIntegersAndNothingElsePasses) {
  EXPECT_EQ(parseInt64("9007199254740993"), 9007199254740993LL);  // 2^53 + 1: no double holds it
  EXPECT_EQ(parseInt64(" -42 "), -42);
  EXPECT_EQ(parseInt64("9223372036854775807"), INT64_MAX);
  EXPECT_FALSE(parseInt64("9223372036854775808"));  // one past the range
  EXPECT_FALSE(parseInt64("1e300"));
  EXPECT_FALSE(parseInt64("12.0"));
  EXPECT_FALSE(parseInt64(""));
}

}  // namespace
}  // namespace nav
