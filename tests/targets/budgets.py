#!/usr/bin/env python3
"""Size, static-state, stack and symbol budgets of the on-board libraries on a flight target.

Builds lfe_fsw and lfe_hal for one target at -Os with GCC's -fcallgraph-info=su and
-fstack-usage, then measures:

  text_bytes, data_bytes, bss_bytes   `<prefix>size -t` totals over liblfe_fsw.a + liblfe_hal.a
  compensator_bytes, runner_bytes     sizeof(lfe::Compensator), sizeof(lfe::hal::CycleRunner):
                                      the static objects the integrator allocates
                                      (tests/targets/state_size.cpp, read back with nm -S)
  stack_bytes_cycle, stack_bytes_table
                                      worst-case stack depth from CycleRunner::runCycle and from
                                      Compensator::installTable: call graph of every translation
                                      unit of both libraries (.ci files), own frame + deepest callee
  audit_clean, needs_from_outside, forbidden
                                      undefined symbols of the archives minus those they define,
                                      checked against the flight rules (no heap, exceptions,
                                      unwinding, assert, abort, libm transcendentals; sqrt allowed)

The stack figures cover the libraries' own code only. Everything the bound cannot include is
listed per root in stack_details, never dropped: recursion (cycles), frames of dynamic size,
and callees of unknown size (indirect calls: the integrator's port implementations; external
functions such as memset/memcpy/sqrt; compiler runtime helpers). Their stack comes on top.
Calls the .ci graph does not show (PowerPC's out-of-line register save/restore branches) are
taken from the objects' call relocations and listed too. Tail calls are counted as calls (the
bound is conservative there).

Writes a JSON report and prints a summary. Exit status: 0 if the build succeeds and the symbol
audit is clean; 1 if the audit finds a forbidden symbol (or, with --fail-on-budget, a budget is
exceeded); 2 if configuring, building or measuring fails.
"""

import argparse
import json
import re
import shlex
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path
from types import SimpleNamespace

TARGETS = {
    "cortex-m7": {
        "toolchain": "toolchain/cortex-m7.cmake",
        "platform": "cortex-m7",
        "prefix": "arm-none-eabi-",
        # The budgets for Cortex-M7 at -Os.
        "budgets": {"text_bytes": 32 * 1024, "data_bss_bytes": 8 * 1024,
                    "stack_bytes_cycle": 2 * 1024},
    },
    "ppc750": {
        "toolchain": "toolchain/ppc750-linux.cmake",
        "platform": "ppc750",
        "prefix": "powerpc-linux-gnu-",
        "budgets": {},
    },
}

LIBRARIES = ("lfe_fsw", "lfe_hal")
OPT_FLAGS = "-Os -DNDEBUG -fcallgraph-info=su -fstack-usage"

# Same rule as tests/audit_symbols.sh (the host audit), applied to the target's archives, plus
# ARM EHABI's personality routines (__aeabi_unwind_cpp_pr0/1/2: unwinding, like _Unwind_*).
FORBIDDEN = re.compile(
    r"^(malloc|free|calloc|realloc|aligned_alloc|posix_memalign|_Znw.*|_Zna.*|_Zdl.*|_Zda.*"
    r"|__cxa_.*|_Unwind_.*|__gxx_personality.*|__aeabi_unwind_cpp_pr\d+"
    r"|__assert_fail|__assert_func|abort"
    r"|(a?(sin|cos|tan)h?|atan2|exp|exp2|expm1|log|log2|log10|log1p|pow|cbrt|hypot|sincos)[fl]?)$")

ROOTS = {
    # name: (demangled prefix to match, what it is)
    "cycle": ("lfe::hal::CycleRunner::runCycle(double, lfe::CycleOutput&)",
              "one cycle: drain ports, decode, step, send TM"),
    # size_t mangles as unsigned long (64-bit) or unsigned int (32-bit targets).
    "table": ("lfe::Compensator::installTable(unsigned char const*, unsigned ",
              "table installation (decodeTable)"),
}

INDIRECT = "__indirect_call"
# PowerPC -Os out-of-line register save/restore routines (libgcc crtsavres). The compiler emits
# them as branches in prologues and epilogues (not as calls, so not in the .ci graph); they store
# into and load from the caller's own frame and use no stack of their own.
FRAME_NEUTRAL = re.compile(r"^_(save|rest)(gpr|fpr|vr)_\d+(_x|_t)?$")
# Relocations of direct calls and tail calls.
CALL_RELOC = re.compile(
    r"^(R_ARM_(THM_)?(CALL|JUMP\d+|PC24|PLT32)|R_PPC_(REL24|PLTREL24|LOCAL24PC|REL14\w*|PLT\w*))$")


class Failure(Exception):
    """A step failed: message for the user, optional log path."""

    def __init__(self, message, log=None):
        super().__init__(message)
        self.log = log


def run(cmd, cwd=None, log=None, what=None):
    """Runs cmd; returns stdout. On failure raises Failure naming the step (log kept)."""
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True)
    if log is not None:
        Path(log).write_text("$ " + " ".join(shlex.quote(c) for c in cmd) + "\n" + proc.stdout)
    if proc.returncode != 0:
        tail = "\n".join(proc.stdout.splitlines()[-40:])
        raise Failure("%s failed (exit %d): %s\n%s" % (
            what or cmd[0], proc.returncode, " ".join(shlex.quote(c) for c in cmd), tail), log)
    return proc.stdout


def tool(prefix, name):
    path = shutil.which(prefix + name)
    if path is None:
        if name == "c++filt" and shutil.which("c++filt"):
            return shutil.which("c++filt")
        raise Failure("tool not found: %s%s (cross toolchain installed? "
                      "toolchain/install-target-deps.sh)" % (prefix, name))
    return path


# ---------------------------------------------------------------- build

def build(args, spec, build_dir):
    src = Path(args.source)
    configure = ["cmake", "-S", str(src), "-B", str(build_dir), "-G", "Ninja",
                 "-DCMAKE_TOOLCHAIN_FILE=%s" % (src / spec["toolchain"]),
                 "-DLFE_PLATFORM=%s" % spec["platform"],
                 "-DLFE_BUILD_HOST=OFF", "-DLFE_BUILD_TESTS=OFF",
                 "-DCMAKE_BUILD_TYPE=Release",
                 "-DCMAKE_CXX_FLAGS_RELEASE=%s" % OPT_FLAGS,
                 "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"]
    build_dir.mkdir(parents=True, exist_ok=True)
    run(configure, log=build_dir / "budgets-configure.log", what="configure")
    run(["cmake", "--build", str(build_dir), "--target", *LIBRARIES, "--parallel", str(args.jobs)],
        log=build_dir / "budgets-build.log", what="build of %s" % " ".join(LIBRARIES))


def compile_entries(build_dir):
    """compile_commands.json entries of both libraries: {lib: [(entry, argv, output path)]}."""
    db = build_dir / "compile_commands.json"
    if not db.exists():
        raise Failure("no %s (CMAKE_EXPORT_COMPILE_COMMANDS)" % db)
    out = {lib: [] for lib in LIBRARIES}
    for entry in json.loads(db.read_text()):
        argv = entry.get("arguments") or shlex.split(entry["command"])
        if "-o" not in argv:
            continue
        output = Path(entry["directory"]) / argv[argv.index("-o") + 1]
        for lib in LIBRARIES:
            if "/CMakeFiles/%s.dir/" % lib in str(output):
                out[lib].append((entry, argv, output))
    for lib in LIBRARIES:
        if not out[lib]:
            raise Failure("no compile command for %s in %s" % (lib, db))
    return out


def archive(build_dir, lib):
    path = build_dir / "lib" / ("lib%s.a" % lib)
    if not path.exists():
        raise Failure("missing archive %s" % path)
    return path


# ---------------------------------------------------------------- sizes

def sizes(prefix, archives):
    out = run([tool(prefix, "size"), "-t", *map(str, archives)], what="size")
    for line in out.splitlines():
        if line.rstrip().endswith("(TOTALS)"):
            text, data, bss = (int(x) for x in line.split()[:3])
            return text, data, bss
    raise Failure("no TOTALS line in size -t output:\n" + out)


def state_sizes(args, prefix, build_dir, entries):
    """Compiles tests/targets/state_size.cpp like hal/runner/cycle_runner.cpp; reads nm -S."""
    src = Path(args.source) / "tests" / "targets" / "state_size.cpp"
    model = [e for e in entries["lfe_hal"] if e[0]["file"].endswith("runner/cycle_runner.cpp")]
    if not model:
        raise Failure("no compile command for hal/runner/cycle_runner.cpp")
    entry, argv, _ = model[0]
    obj = build_dir / "budgets-state" / "state_size.o"
    obj.parent.mkdir(parents=True, exist_ok=True)
    cmd, skip = [], False
    for i, a in enumerate(argv):
        if skip:
            skip = False
            continue
        if a in ("-MT", "-MF", "-MQ", "-o", "-c"):
            skip = True
            continue
        if a in ("-MD", "-MMD") or a.startswith("-fcallgraph-info") or a == "-fstack-usage":
            continue
        if i > 0 and Path(a).name == "cycle_runner.cpp":
            continue
        cmd.append(a)
    cmd += ["-o", str(obj), "-c", str(src)]
    run(cmd, cwd=entry["directory"], log=obj.parent / "compile.log",
        what="compile of tests/targets/state_size.cpp")
    out = run([tool(prefix, "nm"), "-S", "-P", "-t", "d", "--defined-only", str(obj)], what="nm -S")
    found = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) == 4 and f[0].startswith("lfe_budget_"):
            found[f[0][len("lfe_budget_"):]] = int(f[3], 10)
    names = ["compensator_size", "runner_size", "cycle_output_size", "table_service_size", "table_store_size",
             "compensator_align", "runner_align", "cycle_output_align"]
    missing = [n for n in names if n not in found]
    if missing:
        raise Failure("state_size.o lacks symbols: %s\n%s" % (", ".join(missing), out))
    return found


# ---------------------------------------------------------------- call graph

TOKEN = re.compile(r'"((?:[^"\\]|\\.)*)"|([A-Za-z_][\w]*)|(\{|\}|:)|(\s+)|(.)', re.S)


def parse_vcg(text):
    """Yields (kind, {attr: value}) for every node/edge of a GCC .ci (VCG) file."""
    tokens = []
    for m in TOKEN.finditer(text):
        if m.group(1) is not None:
            s = m.group(1)
            s = re.sub(r"\\(.)", lambda e: "\n" if e.group(1) == "n" else e.group(1), s)
            tokens.append(("str", s))
        elif m.group(2) is not None:
            tokens.append(("id", m.group(2)))
        elif m.group(3) is not None:
            tokens.append(("p", m.group(3)))
        elif m.group(5) is not None:
            tokens.append(("p", m.group(5)))
    i, n = 0, len(tokens)
    while i < n:
        kind, val = tokens[i]
        if (kind == "id" and val in ("node", "edge") and i + 2 < n and tokens[i + 1] == ("p", ":")
                and tokens[i + 2] == ("p", "{")):
            i += 3
            attrs = {}
            while i < n and tokens[i] != ("p", "}"):
                if (tokens[i][0] == "id" and i + 2 < n and tokens[i + 1] == ("p", ":")):
                    attrs[tokens[i][1]] = tokens[i + 2][1]
                    i += 3
                else:
                    i += 1
            yield val, attrs
        i += 1


STACK_LINE = re.compile(r"^(\d+) bytes \(([^)]*)\)$")
# Worst qualifier wins when a function is defined in several units (unknown ones rank worst).
QUAL_RANK = {"static": 0, "dynamic,bounded": 1, "dynamic": 2}


def bare(title):
    """Symbol name of a .ci title: local functions are titled 'file:symbol'."""
    return title.rpartition(":")[2]


SYMTAB = re.compile(r"^([0-9a-fA-F]+) (.{7}) (\S+)\t([0-9a-fA-F]+)\s+(.*)$")


def object_symbols(objdump, obj):
    """Function symbols of an object: {name: (section, value, binding)}, binding l, g or w."""
    out = run([objdump, "-t", str(obj)], what="objdump -t")
    syms = {}
    for line in out.splitlines():
        m = SYMTAB.match(line)
        if m and "F" in m.group(2):
            flags = m.group(2)
            binding = "w" if flags[1] == "w" else ("l" if flags[0] == "l" else "g")
            syms[m.group(5)] = (m.group(3), int(m.group(1), 16), binding)
    return syms


def object_calls(objdump, obj):
    """{function symbol: {(callee symbol, offset)}} from the call relocations of an object."""
    out = run([objdump, "-dr", "--no-show-raw-insn", str(obj)], what="objdump -dr")
    calls, func = defaultdict(set), None
    head = re.compile(r"^[0-9a-fA-F]+ <(.+)>:$")
    reloc = re.compile(r"^\s+([0-9a-fA-F]+):\s+(R_\w+)\s+(\S+)")
    for line in out.splitlines():
        m = head.match(line)
        if m:
            func = m.group(1)
            calls.setdefault(func, set())
            continue
        m = reloc.match(line)
        if m and func and CALL_RELOC.match(m.group(2)):
            sym = re.sub(r"[+-]0x[0-9a-fA-F]+$", "", m.group(3))
            calls[func].add((sym, m.group(1)))
    return calls


class CallGraph:
    """The call graph of all translation units, nodes keyed by .ci title (mangled name; GCC
    prefixes functions that are not unique across units, inline/COMDAT and local ones, with
    'file:'). finish() merges aliases (C1/C2 constructors at one address) and the copies of one
    inline function in several units (the linker keeps one: largest frame, union of callees)."""

    def __init__(self):
        self.stack, self.qual, self.where = {}, {}, {}
        self.edges = defaultdict(set)    # title -> callee titles
        self.sites = defaultdict(set)    # (caller, callee) -> call sites
        self.canon = {}                  # title -> title it stands for
        self.shared = defaultdict(set)   # symbol -> titles of its non-local definitions
        self.added = []                  # calls found only in relocations
        self.warnings = []
        self.units = 0

    def add_unit(self, tu, ci_text, su_count, symtab, calls):
        self.units += 1
        m = re.search(r'graph:\s*\{\s*title:\s*"((?:[^"\\]|\\.)*)"', ci_text)
        prefix = (m.group(1) if m else tu) + ":"
        parsed = list(parse_vcg(ci_text))
        defined = set()
        for kind, a in parsed:
            if kind != "node" or "title" not in a:
                continue
            t = a["title"]
            lines = a.get("label", "").split("\n")
            hits = [x for x in (STACK_LINE.match(l) for l in lines[1:]) if x]
            if not hits:
                continue
            defined.add(t)
            b, q = int(hits[0].group(1)), hits[0].group(2)
            self.stack[t] = max(b, self.stack.get(t, 0))
            if QUAL_RANK.get(q, 3) >= QUAL_RANK.get(self.qual.get(t, "static"), 3):
                self.qual[t] = q
            self.where[t] = lines[1]
        if su_count is not None and su_count != len(defined):
            self.warnings.append("%s: %d functions in .su but %d with stack usage in .ci"
                                 % (tu, su_count, len(defined)))
        for kind, a in parsed:
            if kind == "edge" and "sourcename" in a and "targetname" in a:
                s, d = a["sourcename"], a["targetname"]
                self.edges[s].add(d)
                if "label" in a:
                    self.sites[(s, d)].add(a["label"])

        def title_of(sym):
            if prefix + sym in defined:
                return prefix + sym
            return sym if sym in defined else None

        # Aliases: function symbols at one address of one section (C1/C2, D1/D2, ICF).
        groups = defaultdict(list)
        for sym, (sec, val, _binding) in symtab.items():
            groups[(sec, val)].append(sym)
        rep_sym = {}
        for members in groups.values():
            reps = [x for x in sorted(members) if title_of(x)]
            if not reps:
                for x in members:
                    self.warnings.append("%s: function %s has no stack usage in .ci" % (tu, x))
                continue
            for x in members:
                rep_sym[x] = reps[0]
                if title_of(x):
                    continue
                keys = [prefix + x] + ([x] if symtab[x][2] != "l" else [])
                for k in keys:
                    self.canon.setdefault(k, title_of(reps[0]))
        for t in defined:
            info = symtab.get(bare(t))
            if info and info[2] != "l":
                self.shared[bare(t)].add(t)

        def norm(sym):
            return rep_sym.get(sym, sym)

        # Direct calls the .ci graph does not show (the object's relocations): added, listed.
        for func, callees in sorted(calls.items()):
            if func not in rep_sym:
                continue
            caller = title_of(rep_sym[func])
            have = {norm(bare(d)) for d in self.edges[caller]}
            for callee, site in sorted(callees):
                if callee.startswith("."):
                    self.warnings.append("%s: %s calls into section %s: callee taken as unknown"
                                         % (tu, func, callee))
                    callee = INDIRECT
                if norm(callee) in have:
                    continue
                target = title_of(norm(callee)) or callee
                self.edges[caller].add(target)
                self.sites[(caller, target)].add("%s+0x%s (relocation)" % (func, site))
                have.add(norm(callee))
                self.added.append((caller, target))

    def resolve(self, t):
        seen = set()
        while t in self.canon and t not in seen:
            seen.add(t)
            t = self.canon[t]
        return t

    def finish(self):
        """Returns the merged graph: (stack, qual, where, edges, sites)."""
        for sym, titles in self.shared.items():
            for t in titles:
                if t != sym:
                    self.canon[t] = sym
        stack, qual, where = {}, {}, {}
        edges, sites = defaultdict(set), defaultdict(set)
        for t, b in self.stack.items():
            c = self.resolve(t)
            stack[c] = max(b, stack.get(c, 0))
            q = self.qual.get(t, "static")
            if QUAL_RANK.get(q, 3) >= QUAL_RANK.get(qual.get(c, "static"), 3):
                qual[c] = q
            where.setdefault(c, self.where.get(t, ""))
        for s, ds in self.edges.items():
            for d in ds:
                cs, cd = self.resolve(s), self.resolve(d)
                edges[cs].add(cd)
                sites[(cs, cd)] |= self.sites.get((s, d), set())
        self.added = [(self.resolve(s), self.resolve(d)) for s, d in self.added]
        return stack, qual, where, edges, sites


def call_name(demangled):
    """Function name without its parameter list (for the worst-path line)."""
    s = re.sub(r"( const| volatile| &| &&)*$", "", demangled)
    if not s.endswith(")"):
        return demangled
    depth = 0
    for i in range(len(s) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(s[i], 0)
        if depth == 0:
            return s[:i]
    return demangled


def demangler(cxxfilt, symbols):
    syms = sorted(set(symbols))
    proc = subprocess.run([cxxfilt], input="\n".join(syms) + "\n", stdout=subprocess.PIPE,
                          universal_newlines=True, check=True)
    lines = proc.stdout.split("\n")
    return {s: (lines[i] if i < len(lines) and lines[i] else s) for i, s in enumerate(syms)}


def analyse_root(g, root, dm):
    """Worst-case stack from root: (bytes, details)."""
    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))
    memo, onstack, cycles = {}, [], []

    def visit(t):
        if t in memo:
            return memo[t]
        if t in onstack:
            cycles.append(onstack[onstack.index(t):] + [t])
            return 0, []
        onstack.append(t)
        best = (0, [])
        for c in sorted(g.edges.get(t, ())):
            r = visit(c)
            if r[0] > best[0]:
                best = r
        onstack.pop()
        res = (g.stack.get(t, 0) + best[0], [t] + best[1])
        memo[t] = res
        return res

    total, path = visit(root)
    reach, todo = {root}, [root]
    while todo:
        t = todo.pop()
        for c in g.edges.get(t, ()):
            if c not in reach:
                reach.add(c)
                todo.append(c)

    def name(t):
        return dm.get(bare(t), bare(t))

    def callers_of(callee):
        out = []
        for s in sorted(reach):
            if callee in g.edges.get(s, ()):
                sites = sorted(g.sites.get((s, callee), ()))
                out.append(name(s) + (" at " + ", ".join(sites) if sites else ""))
        return out

    dynamic = [{"function": name(t), "bytes": g.stack[t], "where": g.where.get(t, "")}
               for t in sorted(reach) if g.qual.get(t) == "dynamic"]
    bounded = [{"function": name(t), "bytes": g.stack[t], "where": g.where.get(t, "")}
               for t in sorted(reach) if g.qual.get(t) == "dynamic,bounded"]
    unknown, neutral = [], []
    for t in sorted(reach):
        if t in g.stack:
            continue
        entry = {"callee": "indirect call (virtual port method or function pointer)"
                 if t == INDIRECT else name(t), "symbol": bare(t), "called_from": callers_of(t)}
        (neutral if FRAME_NEUTRAL.match(bare(t)) else unknown).append(entry)
    seen, recursion = set(), []
    for c in cycles:
        key = tuple(c)
        if key not in seen:
            seen.add(key)
            recursion.append([name(t) for t in c])
    details = {
        "function": name(root),
        "symbol": root,
        "bytes": total,
        "complete": not (recursion or dynamic or unknown),
        "note": "own frames of the libraries' code only; the stack of every unknown callee, "
                "dynamic frame and recursion listed here comes on top",
        "worst_path": [{"function": name(t), "own_bytes": g.stack.get(t, 0)} for t in path],
        "recursion": recursion,
        "dynamic": dynamic,
        "dynamic_bounded": bounded,
        "unknown_callees": unknown,
        "frame_neutral_helpers": neutral,
        "functions_reached": sum(1 for t in reach if t in g.stack),
    }
    return total, details


def stack_analysis(prefix, entries):
    cg = CallGraph()
    objdump = tool(prefix, "objdump")
    for lib in LIBRARIES:
        for entry, _argv, output in entries[lib]:
            stem = output.parent / re.sub(r"\.(obj|o)$", "", output.name)
            ci, su = Path(str(stem) + ".ci"), Path(str(stem) + ".su")
            if not ci.exists():
                raise Failure("no call graph %s for %s (GCC >= 10 with -fcallgraph-info=su?)"
                              % (ci, entry["file"]))
            su_count = None
            if su.exists():
                su_count = len([l for l in su.read_text().splitlines() if l.strip()])
            else:
                cg.warnings.append("no %s (-fstack-usage)" % su)
            cg.add_unit(entry["file"], ci.read_text(), su_count,
                        object_symbols(objdump, output), object_calls(objdump, output))
    stack, qual, where, edges, sites = cg.finish()
    g = SimpleNamespace(stack=stack, qual=qual, where=where, edges=edges, sites=sites)
    titles = set(stack) | set(edges) | {d for ds in edges.values() for d in ds}
    dm = demangler(tool(prefix, "c++filt"), [bare(t) for t in titles])
    results = {}
    for key, (prefix_name, what) in ROOTS.items():
        matches = sorted(t for t in stack if dm.get(bare(t), "").startswith(prefix_name)
                         and "[clone" not in dm.get(bare(t), ""))
        if len(matches) != 1:
            raise Failure("stack root %r: %d matching functions %s" % (prefix_name, len(matches),
                                                                     matches))
        results[key] = analyse_root(g, matches[0], dm)
        results[key][1]["what"] = what
    graph = {"translation_units": cg.units, "functions": len(stack),
             "edges_added_from_relocations": [
                 {"caller": dm.get(bare(s), s), "callee": dm.get(bare(d), d)}
                 for s, d in cg.added],
             "warnings": cg.warnings}
    return results, graph


# ---------------------------------------------------------------- audit

def symbols(nm, lib, undefined):
    flag = "-u" if undefined else "--defined-only"
    out = run([nm, "-A", "-P", flag, str(lib)], what="nm")
    syms = set()
    for line in out.splitlines():
        # "lib.a[member.o]: name type [value size]"
        _, sep, rest = line.partition(": ")
        f = (rest if sep else line).split()
        if f:
            syms.add(f[0])
    return syms


def audit(prefix, archives):
    nm = tool(prefix, "nm")
    per_lib, und_all, def_all = {}, set(), set()
    for lib, path in archives.items():
        und, dfn = symbols(nm, path, True), symbols(nm, path, False)
        per_lib[lib] = sorted(und - dfn)
        und_all |= und
        def_all |= dfn
    needs = sorted(und_all - def_all)
    forbidden = [s for s in needs if FORBIDDEN.match(s)]
    return needs, per_lib, forbidden


# ---------------------------------------------------------------- main

def budgets_check(spec, r):
    checks = {}
    b = spec["budgets"]
    if "text_bytes" in b:
        checks["text_bytes"] = {"measured": r["text_bytes"], "limit": b["text_bytes"]}
    if "data_bss_bytes" in b:
        lib = r["data_bytes"] + r["bss_bytes"]
        checks["data_bss_bytes"] = {"measured": lib, "limit": b["data_bss_bytes"],
                                    "note": "data + bss of the two libraries"}
        ram = lib + r["compensator_bytes"] + r["runner_bytes"]
        checks["data_bss_with_state_bytes"] = {
            "measured": ram, "limit": b["data_bss_bytes"],
            "note": "plus the integrator's static Compensator and CycleRunner"}
        ram_uplink = ram + r["table_service_bytes"] + r["table_store_bytes"]
        checks["data_bss_with_uplink_state_bytes"] = {
            "measured": ram_uplink, "limit": b["data_bss_bytes"],
            "note": "plus the table service (inactive image buffer) and the store (uplink)"}
    if "stack_bytes_cycle" in b:
        checks["stack_bytes_cycle"] = {
            "measured": r["stack_bytes_cycle"], "limit": b["stack_bytes_cycle"],
            "note": "libraries' own frames; unknown callees (ports, memset, ...) come on top"}
    for c in checks.values():
        c["ok"] = c["measured"] <= c["limit"]
    return checks


def summary(r):
    p = print
    p("budgets %s (-Os): lfe_fsw + lfe_hal" % r["target"])
    p("  text %d, data %d, bss %d bytes" % (r["text_bytes"], r["data_bytes"], r["bss_bytes"]))
    p("  static state: Compensator %d bytes (align %d), CycleRunner %d bytes (align %d); "
      "caller's CycleOutput %d bytes" % (r["compensator_bytes"], r["compensator_align"],
                                         r["runner_bytes"], r["runner_align"],
                                         r["cycle_output_bytes"]))
    p("  uplink state: TableService %d bytes, TableStore %d bytes" % (r["table_service_bytes"],
                                                                     r["table_store_bytes"]))
    for key in ROOTS:
        d = r["stack_details"][key]
        p("  stack %s: %d bytes from %s" % (key, d["bytes"], d["function"]))
        p("    worst path: " + " -> ".join("%s [%d]" % (call_name(s["function"]), s["own_bytes"])
                                        for s in d["worst_path"]))
        for u in d["unknown_callees"]:
            if u["symbol"] == INDIRECT:
                p("    + unknown: %s, from %s" % (u["callee"], "; ".join(u["called_from"])))
            else:
                p("    + unknown: %s (%d calling functions)" % (u["callee"], len(u["called_from"])))
        if d["frame_neutral_helpers"]:
            p("    (%d frame-neutral register save/restore helpers: they use the caller's frame)"
              % len(d["frame_neutral_helpers"]))
        for x in d["dynamic"]:
            p("    + DYNAMIC frame: %s (%s)" % (x["function"], x["where"]))
        for x in d["dynamic_bounded"]:
            p("    dynamic, bounded: %s %d bytes" % (x["function"], x["bytes"]))
        for c in d["recursion"]:
            p("    + RECURSION: " + " -> ".join(c))
    for w in r["call_graph"]["warnings"]:
        p("  warning: " + w)
    added = r["call_graph"]["edges_added_from_relocations"]
    neutral = [e for e in added if FRAME_NEUTRAL.match(e["callee"])]
    if neutral:
        p("  %d calls of register save/restore helpers not in .ci, taken from relocations"
          % len(neutral))
    for e in added:
        if e not in neutral:
            p("  call not in .ci, taken from relocations: %s -> %s" % (e["caller"], e["callee"]))
    p("  needs from outside: " + (" ".join(r["needs_from_outside"]) or "nothing"))
    if r["audit_clean"]:
        p("  audit: clean (no heap, exceptions, unwinding, assert, abort or libm transcendentals)")
    else:
        p("  audit: FORBIDDEN " + " ".join(r["forbidden"]))
    for k, c in r["budgets"].items():
        p("  budget %s: %d <= %d %s" % (k, c["measured"], c["limit"], "ok" if c["ok"] else
                                        "EXCEEDED"))


def main():
    here = Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(
        description="Builds lfe_fsw + lfe_hal for a flight target at -Os and reports text/data/"
                    "bss, the integrator's static state, worst-case stack from "
                    "CycleRunner::runCycle and Compensator::installTable, and the symbol audit.",
        epilog="Exit status: 0 ok, 1 audit not clean (or budget exceeded with --fail-on-budget), "
               "2 configure/build/measurement failure. Example: tests/targets/budgets.py "
               "--target cortex-m7 --build-dir /tmp/budgets-m7 --out /tmp/budgets-m7.json")
    ap.add_argument("--target", required=True, choices=sorted(TARGETS))
    ap.add_argument("--source", default=str(here.parent.parent),
                    help="repository root (default: %(default)s)")
    ap.add_argument("--build-dir", help="build directory (default: /tmp/budgets-TARGET)")
    ap.add_argument("--out", help="JSON report (default: BUILD_DIR/budgets.json)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel build jobs (default: 2)")
    ap.add_argument("--fail-on-budget", action="store_true",
                    help="also exit 1 when a budget of the target is exceeded")
    args = ap.parse_args()

    spec = TARGETS[args.target]
    prefix = spec["prefix"]
    build_dir = Path(args.build_dir or "/tmp/budgets-%s" % args.target).resolve()
    out_path = Path(args.out) if args.out else build_dir / "budgets.json"
    r = {"target": args.target, "source": str(Path(args.source).resolve()),
         "build_dir": str(build_dir), "cxx_flags_release": OPT_FLAGS}
    try:
        build(args, spec, build_dir)
        entries = compile_entries(build_dir)
        archives = {lib: archive(build_dir, lib) for lib in LIBRARIES}
        r["text_bytes"], r["data_bytes"], r["bss_bytes"] = sizes(prefix, archives.values())
        st = state_sizes(args, prefix, build_dir, entries)
        r["compensator_bytes"], r["runner_bytes"] = st["compensator_size"], st["runner_size"]
        r["table_service_bytes"] = st["table_service_size"]
        r["table_store_bytes"] = st["table_store_size"]
        r["cycle_output_bytes"] = st["cycle_output_size"]
        r["compensator_align"], r["runner_align"] = st["compensator_align"], st["runner_align"]
        roots, graph = stack_analysis(prefix, entries)
        r["stack_bytes_cycle"] = roots["cycle"][0]
        r["stack_bytes_table"] = roots["table"][0]
        r["stack_details"] = {k: v[1] for k, v in roots.items()}
        r["call_graph"] = graph
        needs, per_lib, forbidden = audit(prefix, archives)
        r["audit_clean"] = not forbidden
        r["needs_from_outside"] = needs
        r["needs_from_outside_by_library"] = per_lib
        r["forbidden"] = forbidden
        r["budgets"] = budgets_check(spec, r)
    except (Failure, OSError, subprocess.CalledProcessError) as e:
        r["error"] = str(e)
        if isinstance(e, Failure) and e.log:
            r["log"] = str(e.log)
        out_path.parent.mkdir(parents=True, exist_ok=True)
        out_path.write_text(json.dumps(r, indent=2) + "\n")
        print("budgets %s: FAILED: %s" % (args.target, e), file=sys.stderr)
        if isinstance(e, Failure) and e.log:
            print("  log: %s" % e.log, file=sys.stderr)
        print("  written: %s" % out_path, file=sys.stderr)
        return 2
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(r, indent=2) + "\n")
    summary(r)
    print("  written: %s" % out_path)
    if not r["audit_clean"]:
        return 1
    if args.fail_on_budget and not all(c["ok"] for c in r["budgets"].values()):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
