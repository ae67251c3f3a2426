#!/usr/bin/env bash
# Redraw every committed figure (studies/figures/committed.list) from the committed results
# files into studies/figures/, as a session does after a snapshot; ctest
# figure.committed_results then checks that the CSVs are what the results give.
#   scripts/redraw_figures.sh [GRANSTUDY]     (default build/granstudy)
set -euo pipefail
cd "$(dirname "$0")/.."
GS=${1:-build/granstudy}
[[ -x $GS ]] || { echo "redraw_figures: $GS is not built (scripts/setup.sh)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0
while read -r results fig study name beside; do
  [[ -z $results || $results == \#* ]] && continue
  inputs=()
  for r in ${results//+/ }; do inputs+=("studies/results/$r.db"); done
  db=${inputs[0]}
  if (( ${#inputs[@]} > 1 )); then
    db="$tmp/$results.db"
    [[ -f $db ]] || "$GS" merge "${inputs[@]}" --into "$db" --results-only > "$tmp/merge.log" 2>&1 ||
      { cat "$tmp/merge.log" >&2; exit 1; }
  fi
  args=()
  [[ $study == - ]] || args=(--study "$study")
  [[ -z ${beside:-} ]] || args+=(--beside "$beside")
  out="$tmp/out-$n"
  "$GS" figure "$fig" --db "$db" "${args[@]}" --studies studies --out "$out" > /dev/null
  dest="studies/figures/$(dirname "$name")"
  base=$(basename "$name")
  mkdir -p "$dest"
  for f in "$out"/*; do
    file=$(basename "$f")
    # A figure committed under another name (fig6 as fig6_tall): its files and the names its
    # gnuplot script reads and writes renamed alike, so `gnuplot fig6_tall.gp` reruns there.
    if [[ $base != "$fig" ]]; then
      file=$base${file#"$fig"}
      [[ $f == *.gp ]] && sed -i -e "s/'$fig\([._-]\)/'$base\1/g" -e "s/gnuplot $fig\.gp/gnuplot $base.gp/" "$f"
    fi
    cp "$f" "$dest/$file"
  done
  from="$fig from ${inputs[*]}"
  [[ $study == - ]] || from+=" (study $study${beside:+, $beside beside})"
  echo "redraw_figures: $from -> studies/figures/$name.*"
  n=$((n + 1))
done < studies/figures/committed.list
echo "redraw_figures: $n figures"
