// What may reach a batch script (runner/slurm.cpp writes it): every value is
// checked here, and `--sbatch-arg` lines are read as sbatch reads an #SBATCH
// line (Slurm 22.05, src/sbatch/opt.c: words split at blanks, '…' and "…"
// group, a backslash escapes; getopt_long's options, long ones abbreviated to
// any unique prefix, short ones clustered), so that none of the options
// granstudy writes itself can be given twice.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace granstudy::runner {

struct BatchValueError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Throws BatchValueError naming `what` when `value` holds a line break, a NUL
// or another control character: a line break would end the #SBATCH line (and
// sbatch stops reading options at the first line that is not one).
void check_batch_value(const std::string& what, const std::string& value);

// `value` as one word of an #SBATCH line: in double quotes, '"' and '\' escaped.
std::string sbatch_word(const std::string& value);

// The words of an #SBATCH line, as sbatch splits it. Throws BatchValueError
// on an unclosed quote.
std::vector<std::string> sbatch_words(const std::string& line);

// The long names of the options one #SBATCH line sets ("mem", "time-min"),
// resolved as getopt_long resolves them; an unknown long option is kept as
// written. Throws BatchValueError for a word that is no option, a short option
// sbatch lacks, a long abbreviation that is ambiguous, or a value missing.
std::vector<std::string> sbatch_options_set(const std::string& line);

// The options granstudy writes itself into every array script (long names).
const std::vector<std::string>& options_granstudy_writes();

// check_batch_value, then: the line sets none of options_granstudy_writes()
// (in any form); throws BatchValueError naming the option and its form.
void check_sbatch_arg(const std::string& line);

}  // namespace granstudy::runner
