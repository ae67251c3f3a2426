#!/usr/bin/env bash
# The committed figures are what the committed results give: each results
# file of studies/results/ (a study's jobs without their states, `granstudy
# merge --results-only`), redrawn, gives the committed CSV and fits byte for
# byte, and is left unchanged by it.
#   tests/committed_results.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
n=0
# studies/figures/committed.list: results file(s), figure, study, committed name, beside (its header says more)
while read -r results fig study name beside; do
  [[ -z $results || $results == \#* ]] && continue
  # a+b: the results files merged first (a figure drawn from two studies' files).
  inputs=()
  for r in ${results//+/ }; do
    [[ -f "$SRC/studies/results/$r.db" ]] || fail "$SRC/studies/results/$r.db is missing"
    inputs+=("$SRC/studies/results/$r.db")
  done
  before=$(cat "${inputs[@]}" | md5sum)
  if (( ${#inputs[@]} == 1 )); then
    db=${inputs[0]}
  else
    db="$DIR/$results.db"
    "$GS" merge "${inputs[@]}" --into "$db" --results-only > /dev/null
  fi
  out="$DIR/$results-$fig-${name//\//-}"
  args=()
  [[ $study == - ]] || args=(--study "$study")
  [[ -z ${beside:-} ]] || args+=(--beside "$beside")
  "$GS" figure "$fig" --db "$db" "${args[@]}" --studies "$SRC/studies" --out "$out" > /dev/null
  [[ $(cat "${inputs[@]}" | md5sum) == "$before" ]] || fail "drawing $fig changed ${inputs[*]}"
  for ext in .csv .fits.json -beside.csv; do
    [[ -f "$SRC/studies/figures/$name$ext" ]] || continue
    cmp -s "$out/$fig$ext" "$SRC/studies/figures/$name$ext" ||
      fail "$fig from $results.db differs from studies/figures/$name$ext: $(diff "$out/$fig$ext" "$SRC/studies/figures/$name$ext" | head -4)"
    n=$((n + 1))
  done
done < "$SRC/studies/figures/committed.list"
echo "committed results: $n committed files redrawn byte for byte"
