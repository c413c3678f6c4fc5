#!/usr/bin/env python3
"""Self-test of tools/function_lengths.py: functions of known length in the shapes the scan
must get right (braces in strings, comments, default arguments, member initialisers,
lambdas, classes), and the --check verdicts on synthetic trees in a temporary folder."""

import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "function_lengths.py")
sys.path.insert(0, os.path.dirname(TOOL))
import function_lengths  # noqa: E402


def body(n):
    """A function body of exactly n lines from the '{' line to the '}' line."""
    return "{\n" + "  ++x;\n" * (n - 2) + "}\n"


def lengths(text):
    return {f.name: (f.first, f.lines) for f in function_lengths.functions_in("x.cc", text)}


class Scan(unittest.TestCase):
    def test_a_function_counts_from_its_first_declaration_line_to_its_closing_brace(self):
        text = "// comment { not code\n#include <x>\nint\nf(int a,\n  int b) " + body(5)
        self.assertEqual(lengths(text), {"f": (3, 7)})

    def test_braces_in_literals_comments_and_macros_are_not_code(self):
        text = ('#define OPEN {\n'
                'const char* g() {\n'
                '  /* } */ const char* s = "}}";  // }\n'
                "  char c = '}';\n"
                '  const char* r = R"x(})x";\n'
                "  return s;\n"
                "}\n")
        self.assertEqual(lengths(text), {"g": (2, 6)})

    def test_default_arguments_initialisers_and_member_initialisers_are_not_bodies(self):
        text = ("const int kTable[] = {1, 2,\n  3};\n"
                "struct P { int a; };\n"
                "void h(P p = {}, int k = 1) " + body(4) +
                "class C : public B {\n"
                " public:\n"
                "  C(int a) : a_{a}, b_(a), c_{} " + body(3) +
                "  int get() const noexcept override { return a_; }\n"
                "  auto twice() const -> int { return 2 * a_; }\n"
                " private:\n  int a_{0};\n};\n")
        self.assertEqual(lengths(text), {"h": (4, 4), "C::C": (10, 3), "C::get": (13, 1),
                                         "C::twice": (14, 1)})

    def test_what_is_nested_in_a_body_belongs_to_that_function(self):
        text = ("namespace quadsim {\nnamespace {\n"
                "int outer() {\n"
                "  auto f = [](int v) { return v; };\n"
                "  struct Local { int m() { return 1; } };\n"
                "  if (f(1)) { for (;;) { break; } }\n"
                "  return Local{}.m();\n"
                "}\n"
                "}  // namespace\n}\n"
                'extern "C" {\nint c_api(void) { return 0; }\n}\n')
        self.assertEqual(lengths(text), {"outer": (3, 6), "c_api": (12, 1)})

    def test_out_of_class_definitions_operators_templates_and_test_macros(self):
        text = ("template <typename T>\nT Box<T>::get() const { return t_; }\n"
                "double Vec::operator[](int i) const { return v[i]; }\n"
                "bool Vec::operator()(int i) { return i; }\n"
                "TEST(Suite, Case) " + body(3))
        self.assertEqual(lengths(text), {"Box<T>::get": (1, 2), "Vec::operator[]": (3, 1),
                                         "Vec::operator()": (4, 1), "TEST(Suite, Case)": (5, 3)})


def check(files, allow):
    with tempfile.TemporaryDirectory(prefix="function_lengths_") as root:
        for rel, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                f.write(text)
        allow_path = os.path.join(root, "allow.txt")
        with open(allow_path, "w", encoding="utf-8") as f:
            f.write("# long ones\n" + allow)
        p = subprocess.run([sys.executable, TOOL, "--check", "--limit", "120", "--allow", allow_path,
                            root], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr


class Check(unittest.TestCase):
    TREE = {
        "engine/a.cc": "int atLimit() " + body(120),
        "app/b.cc": "\nint Runner::longOne() " + body(130),
        "tests/t.cc": "TEST(Long, Test) " + body(300),
        "bench/b.cc": "int main() " + body(300),
    }

    def test_passes_when_every_long_production_function_is_listed(self):
        code, out = check(self.TREE, "app/b.cc Runner::longOne  # 130 lines\n")
        self.assertEqual(code, 0, out)
        self.assertIn("1 over 120 lines (1 allowed by the list)", out)

    def test_fails_on_a_long_function_not_listed(self):
        tree = dict(self.TREE, **{"hil/c.h": "inline int grown() " + body(121)})
        code, out = check(tree, "app/b.cc Runner::longOne\n")
        self.assertEqual(code, 1, out)
        self.assertIn("hil/c.h:1: grown is 121 lines, over the limit of 120: split it", out)

    def test_fails_on_a_listed_function_back_within_the_limit(self):
        tree = dict(self.TREE, **{"app/b.cc": "int Runner::longOne() " + body(60)})
        code, out = check(tree, "app/b.cc Runner::longOne\n")
        self.assertEqual(code, 1, out)
        self.assertIn("allow.txt:2: app/b.cc Runner::longOne is 60 lines now, within the limit of "
                      "120: remove the line", out)

    def test_fails_on_a_listed_function_that_is_gone(self):
        code, out = check(self.TREE, "app/b.cc Runner::longOne\napp/gone.cc vanished\n")
        self.assertEqual(code, 1, out)
        self.assertIn("allow.txt:3: app/gone.cc vanished: no such function any more", out)


if __name__ == "__main__":
    unittest.main(verbosity=2)
