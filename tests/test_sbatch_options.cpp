// What reaches a batch script (runner/sbatch_options.hpp): an #SBATCH line
// read as sbatch reads it (words, quotes, getopt_long's abbreviations and
// clustered short options), the options granstudy writes refused in every
// form and no other, and no value with a line break.
#include <gtest/gtest.h>

#include "runner/sbatch_options.hpp"

namespace granstudy::runner {
namespace {

bool refused(const std::string& line) {
  try {
    check_sbatch_arg(line);
    return false;
  } catch (const BatchValueError&) {
    return true;
  }
}

TEST(SbatchOptions, WordsSplitAsSbatchSplitsThem) {
  EXPECT_EQ(sbatch_words(R"(--comment "a b" -J 'c d' e\ f)"),
            (std::vector<std::string>{"--comment", "a b", "-J", "c d", "e f"}));
  EXPECT_EQ(sbatch_words(sbatch_word(R"(/a b/"q"/\x)")), (std::vector<std::string>{R"(/a b/"q"/\x)"}));
  EXPECT_THROW(sbatch_words("--comment 'open"), BatchValueError);
}

TEST(SbatchOptions, OptionsResolveAsGetoptLongResolvesThem) {
  EXPECT_EQ(sbatch_options_set("--mem=4G --exclusive"), (std::vector<std::string>{"mem", "exclusive"}));
  EXPECT_EQ(sbatch_options_set("-A proj -Qa 0-3"), (std::vector<std::string>{"account", "quiet", "array"}));
  EXPECT_EQ(sbatch_options_set("--arr=1 --partit debug"), (std::vector<std::string>{"array", "partition"}));
  EXPECT_EQ(sbatch_options_set("--time-min=10 --ntasks-per-node=1"),
            (std::vector<std::string>{"time-min", "ntasks-per-node"}));
  EXPECT_EQ(sbatch_options_set("--comment -a"), (std::vector<std::string>{"comment"}));  // -a is the comment
  EXPECT_THROW(sbatch_options_set("--tim=5"), BatchValueError);                          // --time or --time-min
  EXPECT_THROW(sbatch_options_set("-Z"), BatchValueError);
  EXPECT_THROW(sbatch_options_set("--mem"), BatchValueError);
  EXPECT_THROW(sbatch_options_set("constraint=x"), BatchValueError);
}

TEST(SbatchOptions, TheOptionsGranstudyWritesAreRefusedInEveryFormAndNoOther) {
  for (const char* own : {"--array=0-9", "-a 0-99", "-a0-99", "--arr 1", "-o out.txt", "--output=x", "-t 1",
                          "--time 10", "-c 64", "--cpus-per-task=2", "--no-requeue", "--requeue", "-p debug",
                          "--partition=x", "-J name", "--job-name=n", "-n 2", "--ntasks=2", "--signal=B:USR1@9",
                          "--open-mode=truncate", "--mem=1G -t 1", "-vQa 3"})
    EXPECT_TRUE(refused(own)) << own;
  for (const char* other : {"--time-min=10", "--ntasks-per-node=1", "--mem=4G", "--exclusive", "-A proj",
                            "--constraint=avx512", "--qos=long", "--comment='two words'", "--mail-type=END",
                            "--some-later-option value"})
    EXPECT_FALSE(refused(other)) << other;
}

TEST(SbatchOptions, NoValueWithALineBreakOrControlCharacter) {
  EXPECT_THROW(check_batch_value("--partition", "debug\ntouch x"), BatchValueError);
  EXPECT_THROW(check_batch_value("--dir", "/a\rb"), BatchValueError);
  EXPECT_THROW(check_batch_value("--dir", std::string("/a\0b", 4)), BatchValueError);
  EXPECT_NO_THROW(check_batch_value("--dir", "/a b/'q'/$(x)"));
  EXPECT_TRUE(refused("--comment=x\n#SBATCH --array=1"));
}

}  // namespace
}  // namespace granstudy::runner
