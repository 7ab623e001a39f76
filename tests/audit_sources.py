#!/usr/bin/env python3
"""AUD-003: the flight sources are standard C++17 and keep the flight rules, whatever compiler
builds them.

In every file of fsw/ and hal/ (hal/host/, the host adapters, aside), with comments and string
literals removed:
  - no compiler-specific construct (__builtin_*, __attribute__, vector_size, _Pragma, #pragma GCC,
    asm) outside fsw/common/portability.hpp, the one portability header;
  - no call of a libm transcendental (sin, cos, ..., std::sin, ...: on-board code uses
    math/trig.hpp) and no heap (malloc family, new-expressions).
This is the poisoning of portability.hpp restated as a check that needs no particular compiler.

  audit_sources.py ROOT          audit ROOT/fsw and ROOT/hal; exit 1 on a finding
  audit_sources.py --self-test   plants each kind of violation in a scratch tree; exit 1 unless
                                 every one is found and a clean file passes
"""
import os
import re
import sys
import tempfile

PORTABILITY_HEADER = os.path.join("fsw", "common", "portability.hpp")
COMPILER_SPECIFIC = re.compile(
    r"__builtin_\w+|__attribute__|\bvector_size\b|\b_Pragma\b|#\s*pragma\s+GCC|\b__asm__\b|\basm\s*\(")
TRANSCENDENTALS = ("sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh exp exp2 expm1 "
                   "log log2 log10 log1p pow cbrt hypot sincos").split()
LIBM_CALL = re.compile(r"(?<![\w.>])(?:std::)?(?:%s)[fl]?\s*\(" % "|".join(TRANSCENDENTALS))
HEAP = re.compile(r"(?<![\w.>])(?:std::)?(?:malloc|calloc|realloc|free|aligned_alloc)\s*\(|\bnew\s+[\w:(]")


def strip(text):
    """Removes comments and string/char literals, keeping line numbers."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def audit_file(root, rel):
    findings = []
    with open(os.path.join(root, rel), encoding="utf-8") as f:
        code = strip(f.read())
    for lineno, line in enumerate(code.split("\n"), 1):
        if rel != PORTABILITY_HEADER:
            for m in COMPILER_SPECIFIC.finditer(line):
                findings.append("%s:%d: compiler-specific construct '%s' outside %s"
                                % (rel, lineno, m.group(0), PORTABILITY_HEADER))
        for m in LIBM_CALL.finditer(line):
            findings.append("%s:%d: libm transcendental '%s' (use math/trig.hpp)" % (rel, lineno, m.group(0)))
        for m in HEAP.finditer(line):
            findings.append("%s:%d: heap use '%s'" % (rel, lineno, m.group(0)))
    return findings


def audit(root):
    files = []
    for top in ("fsw", "hal"):
        for d, _, names in os.walk(os.path.join(root, top)):
            rel_d = os.path.relpath(d, root)
            if rel_d == os.path.join("hal", "host") or rel_d.startswith(os.path.join("hal", "host") + os.sep):
                continue
            files += [os.path.join(rel_d, n) for n in names if n.endswith((".hpp", ".cpp", ".h"))]
    findings = []
    for rel in sorted(files):
        findings += audit_file(root, rel)
    return sorted(files), findings


def self_test():
    planted = {
        "fsw/a.cpp": "typedef float F4 __attribute__((vector_size(16)));\n",
        "fsw/b.cpp": "void f() { __builtin_memcpy(0, 0, 0); }\n",
        "fsw/c.cpp": "#pragma GCC unroll 4\n",
        "fsw/d.cpp": "double g(double x) { return std::sin(x) + atan2(x, 1.0); }\n",
        "hal/e.cpp": "int* h() { return new int(3); }\n",
        "hal/f.cpp": "void k(void* p) { free(p); }\n",
        "fsw/g.cpp": "_Pragma(\"GCC unroll 2\")\n",
    }
    clean = ("// sin(a/2) in a comment, \"cos(x)\" in a string, sinCos(x) and sine(x) are ours\n"
             "double m(double x) { double s, c; lfe::math::sinCos(x, s, c); return s + c; }\n")
    with tempfile.TemporaryDirectory() as root:
        for rel, text in list(planted.items()) + [("fsw/clean.cpp", clean), ("hal/host/adapter.cpp",
                                                  "double n(double x) { return std::sin(x); }\n"),
                                                  (PORTABILITY_HEADER, "#pragma GCC poison sin\n")]:
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        _, findings = audit(root)
        hit = {f.split(":")[0] for f in findings}
        ok = hit == set(planted)
        print("audit_sources self-test: %d planted violations, %d found in %s; clean file, host adapter "
              "and portability header %s" % (len(planted), len(hit & set(planted)), sorted(hit),
                                             "passed" if not (hit - set(planted)) else "FLAGGED"))
        return 0 if ok else 1


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    files, findings = audit(sys.argv[1])
    for f in findings:
        print("audit_sources: " + f)
    print("audit_sources: %d files of fsw/ and hal/ (hal/host/ aside): %s"
          % (len(files), "clean" if not findings else "%d finding(s)" % len(findings)))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
