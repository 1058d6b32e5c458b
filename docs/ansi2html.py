#!/usr/bin/env python3
"""Turn a `tmux capture-pane -e -p` dump (text with SGR colour codes) into an HTML page
that draws every terminal cell in a fixed-width box, so that Braille dots and box
characters line up whatever font supplies them. Usage: ansi2html.py < in.txt > out.html"""
import html
import re
import sys
import unicodedata

BASIC = ["#000000", "#cd0000", "#00cd00", "#cdcd00", "#3b78ff", "#cd00cd", "#00cdcd", "#e5e5e5"]
BRIGHT = ["#7f7f7f", "#ff0000", "#00ff00", "#ffff00", "#5c8cff", "#ff00ff", "#00ffff", "#ffffff"]
FG, BG = "#d0d0d0", "#1c1c1c"


def xterm(n):
    if n < 8:
        return BASIC[n]
    if n < 16:
        return BRIGHT[n - 8]
    if n < 232:
        n -= 16
        v = [0, 95, 135, 175, 215, 255]
        return "#%02x%02x%02x" % (v[n // 36], v[(n // 6) % 6], v[n % 6])
    g = 8 + (n - 232) * 10
    return "#%02x%02x%02x" % (g, g, g)


def sgr(params, st):
    p = [int(x) if x else 0 for x in params.split(";")] if params else [0]
    i = 0
    while i < len(p):
        c = p[i]
        if c == 0:
            st.update(fg=None, bg=None, bold=False, rev=False, ul=False, it=False, dim=False)
        elif c == 1:
            st["bold"] = True
        elif c == 2:
            st["dim"] = True
        elif c == 3:
            st["it"] = True
        elif c == 4:
            st["ul"] = True
        elif c == 7:
            st["rev"] = True
        elif c == 22:
            st["bold"] = st["dim"] = False
        elif c == 23:
            st["it"] = False
        elif c == 24:
            st["ul"] = False
        elif c == 27:
            st["rev"] = False
        elif 30 <= c <= 37:
            st["fg"] = BASIC[c - 30]
        elif 90 <= c <= 97:
            st["fg"] = BRIGHT[c - 90]
        elif 40 <= c <= 47:
            st["bg"] = BASIC[c - 40]
        elif 100 <= c <= 107:
            st["bg"] = BRIGHT[c - 100]
        elif c == 39:
            st["fg"] = None
        elif c == 49:
            st["bg"] = None
        elif c in (38, 48) and i + 2 < len(p) and p[i + 1] == 5:
            st["fg" if c == 38 else "bg"] = xterm(p[i + 2])
            i += 2
        elif c in (38, 48) and i + 4 < len(p) and p[i + 1] == 2:
            st["fg" if c == 38 else "bg"] = "#%02x%02x%02x" % tuple(p[i + 2:i + 5])
            i += 4
        i += 1


def main():
    st = dict(fg=None, bg=None, bold=False, rev=False, ul=False, it=False, dim=False)
    rows = []
    for line in sys.stdin.read().split("\n"):
        cells = []
        for tok in re.split(r"(\x1b\[[0-9;]*m)", line):
            m = re.fullmatch(r"\x1b\[([0-9;]*)m", tok)
            if m:
                sgr(m.group(1), st)
                continue
            for ch in tok:
                if unicodedata.category(ch).startswith("C"):
                    continue
                fg, bg = st["fg"] or FG, st["bg"] or BG
                if st["rev"]:
                    fg, bg = bg, fg
                style = "color:%s;background:%s" % (fg, bg)
                if st["bold"]:
                    style += ";font-weight:bold"
                if st["ul"]:
                    style += ";text-decoration:underline"
                if st["it"]:
                    style += ";font-style:italic"
                if st["dim"]:
                    style += ";opacity:0.6"
                cells.append('<span style="%s">%s</span>' % (style, html.escape(ch) if ch != " " else "&nbsp;"))
        rows.append("<div>" + "".join(cells) + "</div>")
    while rows and rows[-1] == "<div></div>":
        rows.pop()
    print(
        "<!doctype html><meta charset=utf-8><style>"
        "body{margin:0;background:%s;overflow:hidden}"
        ".t{padding:10px;font:16px/20px 'DejaVu Sans Mono',monospace;display:inline-block}"
        ".t div{white-space:nowrap;height:20px}"
        ".t span{display:inline-block;width:10px;height:20px;overflow:hidden;text-align:center;vertical-align:top}"
        "</style><div class=t>%s</div>" % (BG, "".join(rows))
    )


main()
