#!/usr/bin/env bash
# report.html in a real browser (issue 54): the committed page opened by
# headless Chromium (Debian's chromium-headless-shell) with every network
# request refused. A copy of the page, with a script appended, writes what
# the browser laid out into the DOM: each figure's SVG box and how many
# shapes it drew; the test checks every figure is laid out (a box of at least
# 300 x 150 px, dozens of shapes) and that a screenshot is not blank. The page
# itself must ask for nothing external: no src, href or url() off the page.
#   tests/report_browser.sh REPORT_DIR WORKDIR
set -euo pipefail
REPORT=$(cd "$1" && pwd)
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
BROWSER=$(command -v chromium-headless-shell || command -v chromium || true)
[[ -n $BROWSER ]] || fail "no headless Chromium (scripts/setup.sh installs chromium-headless-shell)"
page="$REPORT/report.html"
# 1. Nothing external in the page itself.
if grep -Eoi '(src|href)="(https?:|//)[^"]*"|url\((https?:|//)[^)]*\)|<link[^>]*stylesheet|<script[^>]*src=' "$page" > "$DIR/external.txt"; then
  fail "the page requests something external: $(head -3 "$DIR/external.txt")"
fi
# 2. Laid out by the browser: a copy with a probe script, its DOM dumped.
python3 - "$page" "$DIR/probe.html" <<'PY'
import sys
html = open(sys.argv[1], encoding="utf-8").read()
probe = """<script>
window.addEventListener('load', () => {
  const rows = [];
  document.querySelectorAll('figure').forEach(f => {
    const svg = f.querySelector('svg');
    if (!svg) { rows.push(f.id + ' nosvg 0 0 0'); return; }
    const r = svg.getBoundingClientRect();
    const shapes = svg.querySelectorAll('path,line,circle,rect,polyline,polygon,text').length;
    rows.push(f.id + ' svg ' + Math.round(r.width) + ' ' + Math.round(r.height) + ' ' + shapes);
  });
  const pre = document.createElement('pre');
  pre.id = 'layout-probe';
  pre.textContent = 'FIGURES ' + rows.length + '\\n' + rows.join('\\n') + '\\nEND';
  document.body.appendChild(pre);
});
</script>"""
open(sys.argv[2], "w", encoding="utf-8").write(html.replace("</body>", probe + "</body>"))
PY
flags=(--headless --no-sandbox --disable-gpu --hide-scrollbars --host-resolver-rules="MAP * ~NOTFOUND"
       --virtual-time-budget=5000 --window-size=1200,3000)
timeout 120 "$BROWSER" "${flags[@]}" --dump-dom "file://$DIR/probe.html" > "$DIR/dom.html" 2> "$DIR/browser.log" ||
  fail "the browser did not load the page: $(tail -3 "$DIR/browser.log")"
python3 - "$DIR/dom.html" "$page" <<'PY'
import html, re, sys
dom = open(sys.argv[1], encoding="utf-8").read()
m = re.search(r'<pre id="layout-probe">(.*?)</pre>', dom, re.S)
if not m:
    sys.exit("FAIL: the probe did not run (no layout in the DOM)")
lines = html.unescape(m.group(1)).split("\n")
expected = len(re.findall(r"<figure ", open(sys.argv[2], encoding="utf-8").read()))
n = int(lines[0].split()[1])
if n != expected or expected == 0:
    sys.exit(f"FAIL: {n} figures laid out, the page has {expected}")
for row in lines[1:-1]:
    fid, kind, w, h, shapes = row.split()
    if kind != "svg" or int(w) < 300 or int(h) < 150 or int(shapes) < 20:
        sys.exit(f"FAIL: figure {fid} not laid out: {kind} {w} x {h} px, {shapes} shapes")
print(f"{n} figures laid out: " + ", ".join(r.split()[0] + " " + r.split()[2] + "x" + r.split()[3] for r in lines[1:-1]))
PY
# 3. A screenshot of the top of the page, not blank.
timeout 120 "$BROWSER" "${flags[@]}" --screenshot="$DIR/page.png" "file://$page" 2>> "$DIR/browser.log" ||
  fail "no screenshot: $(tail -3 "$DIR/browser.log")"
python3 - "$DIR/page.png" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit("FAIL: the screenshot is not a PNG")
pos, idat, w = 8, b"", 0
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR":
        w, h, depth, colour = struct.unpack(">IIBB", body[:10])
    elif kind == b"IDAT":
        idat += body
    pos += 12 + length
raw = zlib.decompress(idat)
# Distinct byte values over the image (filters aside): a blank page has a handful.
distinct = len(set(raw[::7]))
if distinct < 40:
    sys.exit(f"FAIL: the screenshot looks blank ({distinct} distinct byte values)")
print(f"screenshot {w} x {h}: {distinct} distinct byte values")
PY
echo "report.html in headless Chromium: every figure laid out, nothing external, not blank"
