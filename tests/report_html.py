#!/usr/bin/env python3
"""report.html opens offline and is well formed: every element closed in
order, no script, no style sheet, font or image fetched from elsewhere, every
in-page link pointing at an id that exists, one inline <svg> per figure.
  report_html.py REPORT.html FIGURES"""
import sys
from html.parser import HTMLParser

VOID = {"meta", "br", "hr", "img", "input", "link", "source", "area", "base", "col", "wbr"}
SVG_SELF_CLOSING_OK = True


class Check(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.ids, self.links, self.svgs = [], [], set(), [], 0

    def handle_starttag(self, tag, attrs):
        self._attrs(tag, attrs)
        if tag in ("script", "link", "iframe", "object", "embed", "img"):
            self.errors.append(f"<{tag}> is not allowed (self-contained page)")
        if tag == "svg":
            self.svgs += 1
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag, attrs):  # <path .../> inside SVG
        self._attrs(tag, attrs)

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1][0] != tag:
            want = self.stack[-1] if self.stack else ("nothing", (0, 0))
            self.errors.append(f"</{tag}> at line {self.getpos()[0]} closes <{want[0]}> of line {want[1][0]}")
            return
        self.stack.pop()

    def _attrs(self, tag, attrs):
        for k, v in attrs:
            if k == "id":
                self.ids.add(v)
            if k in ("href", "src", "xlink:href") and v is not None:
                if v.startswith("#"):
                    self.links.append(v[1:])
                else:
                    self.errors.append(f"<{tag} {k}={v!r}> reaches outside the page")
            if k == "style" and v and "url(" in v:
                self.errors.append(f"<{tag}> style fetches {v!r}")

    def handle_data(self, data):
        if self.stack and self.stack[-1][0] == "style" and ("@import" in data or "url(" in data):
            self.errors.append("the style sheet fetches something")
        # No literal markdown in the page's text (issue 51, item 6): bold and code marks are tags.
        if not (self.stack and self.stack[-1][0] in ("style", "svg", "text", "code")):
            for mark in ("**", "`", "](#"):
                if mark in data:
                    self.errors.append(f"literal markdown {mark!r} in the text: {data.strip()[:80]!r}")


def main():
    path, figures = sys.argv[1], int(sys.argv[2])
    c = Check()
    c.feed(open(path, encoding="utf-8").read())
    c.close()
    errors = list(c.errors)
    if c.stack:
        errors.append("unclosed: " + ", ".join(f"<{t}> of line {p[0]}" for t, p in c.stack))
    for link in c.links:
        if link not in c.ids:
            errors.append(f"link #{link} has no target")
    if c.svgs != figures:
        errors.append(f"{c.svgs} inline <svg>, {figures} figures written")
    if errors:
        print("FAIL: " + path + ":\n  " + "\n  ".join(errors[:20]), file=sys.stderr)
        sys.exit(1)
    print(f"report.html: well formed, self-contained, {c.svgs} inline figures, {len(c.links)} in-page links")


main()
