#!/usr/bin/env python3
"""Lists the C and C++ functions longer than a number of lines (STYLE.md: "split past ~60
lines, refuse past ~120").

    tools/function_lengths.py [--min N] [ROOT]
        every function of N lines or more (default 60) under ROOT, longest first
    tools/function_lengths.py --check --limit 120 --allow FILE [ROOT]
        exit 1 if a production function (everything outside tests/ and bench/) is longer
        than the limit and not in FILE, or if a function FILE names is no longer over it

A function's length is the number of lines from the first line of its declaration to
the line of its closing brace, both included (what a reader scrolls through).

How: a scan that matches braces, not a compiler. Comments, string and character literals
and preprocessor lines are blanked first; then each `{` met outside any function body is
classified by the text before it: `namespace`/`extern "C"`, a class, struct, union or
enum, an initialiser (after `=` or a name), or, when the text ends in `)` and the
qualifiers a declarator may carry, a function body. Brace initialisers in a constructor's
member-initialiser list are skipped. Everything nested inside a body (lambdas, local
classes) belongs to that function. Standard library only (Debian's python3).
"""

import os
import re
import sys

SOURCE_ENDINGS = (".h", ".hh", ".hpp", ".c", ".cc", ".cpp", ".cxx", ".inl")
NOT_PRODUCTION = ("tests/", "bench/")


def blank(text):
    """text with comments, literals and preprocessor lines replaced by spaces, lines kept."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":  # a preprocessor line, with its continuations
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        line_start = False
        if c == "\n":
            line_start = True
            out.append(c)
            i += 1
        elif text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")) or \
                c in "uUL8" and re.match(r'(?:u8|u|U|L)R"', text[i:i + 4]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            q = text.index('"', i)
            delim_end = text.index("(", q)
            closing = ")" + text[q + 1:delim_end] + '"'
            end = text.find(closing, delim_end)
            end = n if end < 0 else end + len(closing)
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:end]))
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # a digit separator: 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else " " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


QUALIFIERS = r"(?:\s|const|volatile|noexcept(?:\s*\([^()]*\))?|override|final|mutable|&|&&|" \
             r"->\s*[\w:<>,*&\s]+|throw\s*\([^()]*\)|try)*"
FUNCTION_HEAD = re.compile(r"\)" + QUALIFIERS + r"$")
# `) : member_(x), other_` with the next `{` a member's brace initialiser.
INIT_LIST = re.compile(r"\)" + QUALIFIERS + r":(?!:)[^;]*[\w>]\s*$")
CLASS_HEAD = re.compile(r"(?:^|[\s>;])(class|struct|union|enum)\b(?:\s+class\b)?(?:\s+\[\[[^\]]*\]\])?\s*([\w:]*)")
ACCESS_LABEL = re.compile(r"\s*(?:public|protected|private)\s*:(?!:)\s*")
# The end of a constructor's head after its member initialisers: `) : a_(x), b_{y}`.
INIT_LIST_END = re.compile(r"\)" + QUALIFIERS + r":(?!:).*[)}]$", re.S)
MACRO_CALL = re.compile(r"^([A-Z][A-Z0-9_]+)\s*\(([^()]*)\)$")  # TEST(Suite, Case)


def function_name(head):
    """The name a function's head declares, e.g. Runner::run or TEST(Suite, Case)."""
    flat = " ".join(ACCESS_LABEL.sub("", head, count=1).split())
    m = MACRO_CALL.match(flat)
    if m:
        return f"{m.group(1)}({m.group(2).strip()})"
    call = re.search(r"operator\s*\(\s*\)", flat)  # operator(): its own '()' is not the list
    skip = call.end() if call else 0
    depth, first_paren = 0, None
    for k, ch in enumerate(flat):  # the parameter list: the first '(' at template depth 0
        if k < skip:
            continue
        if ch == "<":
            depth += 1
        elif ch == ">" and depth:
            depth -= 1
        elif ch == "(" and depth == 0:
            first_paren = k
            break
    if first_paren is None:
        return "?"
    before = flat[:first_paren].rstrip()
    m = re.search(r"((?:[\w~]+(?:<[^<>]*>)?::)*(?:operator\s*(?:\(\)|[^\s\w(]+|\s\w[\w:\s*&]*)|~?\w+))$", before)
    if not m:
        return "(lambda)" if before.endswith("]") else "?"
    return re.sub(r"\s+", " ", m.group(1)).strip()


class Function:
    def __init__(self, path, name, first, last):
        self.path, self.name, self.first, self.last = path, name, first, last

    @property
    def lines(self):
        return self.last - self.first + 1


def functions_in(path, text):
    code = blank(text)
    starts = [0] + [m.end() for m in re.finditer("\n", code)]

    def line(offset):
        lo, hi = 0, len(starts) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if starts[mid] <= offset:
                lo = mid
            else:
                hi = mid - 1
        return lo + 1

    found = []
    scopes = []  # (kind, name) of each open brace outside function bodies
    head_start = 0
    i, n = 0, len(code)
    parens = 0  # open parentheses in the head: a brace there is a default argument's
    while i < n:
        c = code[i]
        if c in "()":
            parens = max(0, parens + (1 if c == "(" else -1))
        elif c == "{" and parens:
            i = skip_braces(code, i)
            continue
        if c == ";":
            head_start = i + 1
        elif c == "}":
            if scopes:
                scopes.pop()
            head_start = i + 1
        elif c == "{":
            head = code[head_start:i]
            stripped = head.strip()
            if INIT_LIST.search(stripped) and not CLASS_HEAD.search(stripped.split("(")[0]):
                i = skip_braces(code, i)  # a member's brace initialiser: still the head
                continue
            kind, name = classify(stripped)
            if kind == "function":
                end = skip_braces(code, i) - 1
                label = ACCESS_LABEL.match(head)  # `public:` before a method is not part of it
                first = line(head_start + (label.end() if label else len(head) - len(head.lstrip())))
                qualified = "::".join([s for k, s in scopes if k == "class" and s] + [name]) \
                    if "::" not in name and not re.match(r"[A-Z][A-Z0-9_]+\(", name) else name
                found.append(Function(path, qualified, first, line(end)))
                i = end + 1
                head_start = i
                continue
            scopes.append((kind, name))
            head_start = i + 1
        i += 1
    return found


def skip_braces(code, i):
    """The offset just past the brace that closes the one at code[i]."""
    depth = 0
    while i < len(code):
        if code[i] == "{":
            depth += 1
        elif code[i] == "}":
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return i


def parameter_list_start(head):
    """The offset of the '(' that matches the head's last ')'."""
    depth = 0
    for k in range(head.rindex(")"), -1, -1):
        depth += {")": 1, "(": -1}.get(head[k], 0)
        if depth == 0:
            return k
    return 0


def classify(head):
    if re.search(r"(?:^|\s)namespace\b[\w:\s]*$", head) or re.match(r'^extern\s*""$', head):
        return "namespace", ""
    if INIT_LIST_END.search(ACCESS_LABEL.sub("", head, count=1)):
        return "function", function_name(head)
    if FUNCTION_HEAD.search(head):
        before = head[:parameter_list_start(head)].rstrip()
        if before.endswith("]") and not re.search(r"operator\s*\[\s*\]$", before):
            return "function", lambda_name(head)  # `auto f = [](...) {` at namespace scope
        return "function", function_name(head)
    m = CLASS_HEAD.search(head)
    if m and not head.rstrip().endswith("="):
        return "class", m.group(2).split("::")[-1]
    return "other", ""


def lambda_name(head):
    m = re.search(r"(\w+)\s*=\s*\[", head)
    return (m.group(1) + " (lambda)") if m else "(lambda)"


def scan(root):
    """Every function of every source file under root, build folders left out."""
    out = []
    for here, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not (d.startswith(".") or d.startswith("build")
                                                 or os.path.exists(os.path.join(here, d, "CMakeCache.txt"))))
        for f in sorted(files):
            if f.endswith(SOURCE_ENDINGS):
                full = os.path.join(here, f)
                rel = os.path.relpath(full, root).replace(os.sep, "/")
                with open(full, encoding="utf-8", errors="replace") as fh:
                    out.extend(functions_in(rel, fh.read()))
    return out


def read_allow_list(path):
    """{(file, function)} from lines `file function  # comment`."""
    allowed = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            parts = text.split(None, 1)
            if len(parts) != 2:
                raise SystemExit(f"{path}:{number}: expected `file function`, got {text!r}")
            allowed[(parts[0], parts[1].strip())] = number
    return allowed


def check(root, limit, allow_path):
    allowed = read_allow_list(allow_path)
    production = [f for f in scan(root) if not f.path.startswith(NOT_PRODUCTION)]
    longest = {}
    for f in production:
        key = (f.path, f.name)
        if key not in longest or f.lines > longest[key].lines:
            longest[key] = f
    problems = []
    for key, f in sorted(longest.items()):
        if f.lines > limit and key not in allowed:
            problems.append(f"{f.path}:{f.first}: {f.name} is {f.lines} lines, over the limit of "
                            f"{limit}: split it (or, only for code that predates the rule, list it in "
                            f"{os.path.relpath(allow_path, root)})")
    for key, number in sorted(allowed.items(), key=lambda kv: kv[1]):
        f = longest.get(key)
        if f is None:
            problems.append(f"{allow_path}:{number}: {key[0]} {key[1]}: no such function any more: "
                            "remove the line")
        elif f.lines <= limit:
            problems.append(f"{allow_path}:{number}: {key[0]} {key[1]} is {f.lines} lines now, within "
                            f"the limit of {limit}: remove the line so that it stays there")
    for p in problems:
        print(p)
    over = sorted((f for f in longest.values() if f.lines > limit), key=lambda f: -f.lines)
    print(f"function_lengths: {len(production)} production functions, {len(over)} over {limit} lines "
          f"({len(allowed)} allowed by the list)")
    return 1 if problems else 0


def main(argv):
    limit, minimum, allow, do_check, rest = 120, 60, None, False, []
    args = iter(argv)
    for a in args:
        if a == "--check":
            do_check = True
        elif a == "--limit":
            limit = int(next(args))
        elif a == "--min":
            minimum = int(next(args))
        elif a == "--allow":
            allow = next(args)
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            rest.append(a)
    root = os.path.abspath(rest[0] if rest else os.path.join(os.path.dirname(__file__), ".."))
    if do_check:
        if allow is None:
            raise SystemExit("--check needs --allow FILE")
        return check(root, limit, allow)
    for f in sorted(scan(root), key=lambda f: (-f.lines, f.path)):
        if f.lines >= minimum:
            print(f"{f.lines:5}  {f.path}:{f.first}  {f.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
