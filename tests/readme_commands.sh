#!/usr/bin/env bash
# The README's command table is the command registry's (cli/commands.cpp), and
# every registered command answers `granstudy help CMD` and `CMD --help` alike.
set -euo pipefail
GS=$1 README=$2
table=$(sed -n '/^<!-- commands: /,/^<!-- end of commands -->/p' "$README" | sed '1d;$d')
[ -n "$table" ] || { echo "no command table between the markers in $README"; exit 1; }
if ! diff <(echo "$table") <("$GS" help --markdown); then
  echo "README's command table differs from 'granstudy help --markdown' (paste its output between the markers)"
  exit 1
fi
n=0
for cmd in $("$GS" --help | sed -n 's/^  \([a-z]\+\) .*/\1/p'); do
  diff <("$GS" help "$cmd") <("$GS" "$cmd" --help) > /dev/null || { echo "help $cmd differs from $cmd --help"; exit 1; }
  "$GS" help "$cmd" | head -1 | grep -q "^usage: granstudy $cmd" || { echo "help $cmd does not start with its usage"; exit 1; }
  n=$((n + 1))
done
[ "$n" -eq "$(echo "$table" | tail -n +3 | wc -l)" ] || { echo "--help lists $n commands, the table another number"; exit 1; }
echo "command table and help agree for $n commands"
