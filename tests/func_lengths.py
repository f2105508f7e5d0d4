#!/usr/bin/env python3
"""tests/func_lengths.py [--over N] FILE... - the length of every C function
definition in FILE..., in lines from the first line of its signature to its
closing brace, one "LINES FILE:LINE NAME" line each, longest first.

Comments, strings and character literals are skipped, so braces inside them
do not count; a brace block at file level is a function when the text before
it (since the previous ';', '}' or preprocessor line) ends in a parameter list
and is not an initializer (no '=') or a struct/enum/union body (a function
returning a pointer to an array, `double (*f(void))[3]`, counts too)."""
import re
import sys


TYPES = {"void", "char", "short", "int", "long", "float", "double", "signed", "unsigned",
         "const", "static", "inline", "_Bool", "__attribute__"}


def strip(text):
    """text with comments, strings and char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + re.sub(r"[^\n]", " ", text[i + 1:j]) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    with open(path, encoding="utf-8") as f:
        lines = strip(f.read()).split("\n")
    # preprocessor lines (with their continuations) end a declaration's
    # text, as ';' does
    out, cont = [], False
    for l in lines:
        pp = cont or l.lstrip().startswith("#")
        cont = pp and l.rstrip().endswith("\\")
        out.append("" if pp else l)
    lines = out
    depth, head, start, found = 0, "", None, []
    head_line = None
    for ln, line in enumerate(lines, 1):
        for c in line:
            if depth == 0:
                if c == "{":
                    h = re.sub(r"__attribute__\s*\(\((?:[^()]|\([^()]*\))*\)\)", "", head).strip()
                    m = re.search(r"([A-Za-z_]\w*)\s*\([^;{}]*\)\s*\)?\s*(?:\[[^\]]*\]\s*)*$", h)
                    is_fn = (m is not None and "=" not in h and
                             not re.match(r"(typedef\s+)?(struct|enum|union)\b", h))
                    if is_fn:  # the name: the first identifier before a '(' that is no type
                        names = [n for n in re.findall(r"([A-Za-z_]\w*)\s*\(", h) if n not in TYPES]
                        start = (head_line, names[0] if names else m.group(1))
                    else:
                        start = None
                    depth = 1
                    continue
                if c in ";}":
                    head, head_line = "", None
                    continue
                if not c.isspace() and head_line is None:
                    head_line = ln
                head += c
            else:
                if c == "{":
                    depth += 1
                elif c == "}":
                    depth -= 1
                    if depth == 0:
                        if start:
                            found.append((ln - start[0] + 1, path, start[0], start[1]))
                        head, head_line, start = "", None, None
        if depth == 0:
            head += "\n"
    return found


def main(argv):
    over = 0
    if len(argv) > 1 and argv[0] == "--over":
        over, argv = int(argv[1]), argv[2:]
    rows = [r for p in argv for r in functions(p) if r[0] > over]
    for n, p, l, name in sorted(rows, key=lambda r: (-r[0], r[1], r[2])):
        print(f"{n:5d} {p}:{l} {name}")


if __name__ == "__main__":
    main(sys.argv[1:])
