#!/usr/bin/env python3
"""make target-perf: exact instruction counts of the compensator cycle on the emulated flight processors.

For each target (cortex-m7: qemu-system-arm -M mps2-an500 with semihosting; ppc750: qemu-ppc):
  1. builds lfe-perf (sim/bench/lfe_perf.cpp, sim/bench/reference_cycle.cpp) in the preset's build
     directory (configured with `cmake --preset` only when it has never been), and the TCG plugin
     (toolchain/qemu-plugin-build.sh: toolchain/qemu-plugin/lfe_count.c, cached under build/);
  2. exactness checks: `lfe-perf spin N` for two N under the plugin and under qemu's own trace
     (-singlestep -d exec,nochain -dfilter over lfe_perf_spin): the plugin's difference of the two
     interval counts must equal the trace's difference of executed spin instructions; and the
     whole run of step 3 repeated with -singlestep (one instruction per translation block) must
     give every interval the same count;
  3. `lfe-perf run N` under the plugin, markers' addresses from the ELF (nm); the raw count of every
     interval minus the raw count of an empty interval (the markers' constant share: all empty
     intervals must agree) gives the instructions executed between lfe_perf_begin() returning and
     the call of lfe_perf_end(); per scenario mean, max (and its cycle), min, cycle 0 excluded (its
     heads have no earlier sample: a warm-up cycle, cheaper than any other);
and, on the host, the callgrind difference quotient of `lfe-bench step 2000` and `12000` (the
README's method, x86-64). Writes build/targets/perf.json, merges the figures into
build/targets/report.json per target, prints a table and "N passed, M failed"; exit 1 on any failure.
"""

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGETS = {
    "cortex-m7": {"nm": "arm-none-eabi-nm", "thumb": True},
    "ppc750": {"nm": "powerpc-linux-gnu-nm", "thumb": False},
}
SCENARIOS = ["nominal", "stress", "baseline", "baseline_shared", "runner_nominal", "runner_stress"]
WALL_ASSUMPTION = {
    "cortex-m7": ("instructions / (100e6 x IPC) with IPC = 1: optimistic for the M7 here, whose FPv5 "
                  "double division and square root take many clocks each (VDIV.F64, VSQRT.F64) and whose "
                  "memory may add wait states; its dual issue gains back part of it on integer code"),
    "ppc750": ("instructions / (100e6 x IPC) with IPC = 1 at 100 MHz (a RAD750 runs at 110-200 MHz): "
               "the 750 issues two per clock at best, but double division (fdiv) takes ~31 clocks and "
               "there is no hardware square root (sqrt is a libm routine, counted as instructions)"),
}


def log(msg):
    print(msg, flush=True)


def run(cmd, **kw):
    return subprocess.run(cmd, cwd=ROOT, text=True, capture_output=True, **kw)


def build_target(target, out):
    bdir = ROOT / "build" / "targets" / target
    logf = out / f"{target}.perf-build.log"
    with open(logf, "w") as f:
        if not (bdir / "build.ninja").exists():
            r = subprocess.run(["cmake", "--preset", target], cwd=ROOT, stdout=f, stderr=subprocess.STDOUT)
            if r.returncode != 0:
                return None
        r = subprocess.run(["cmake", "--build", str(bdir), "--target", "lfe-perf", "-j2"], cwd=ROOT,
                           stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        log(f"   build FAILED (see {logf.relative_to(ROOT)})")
        return None
    return bdir / "bin" / "lfe-perf"


# ISA 3.0 forms of mffs (RA field): mffsce 1, mffscdrn 20, mffscdrni 21, mffscrn 22, mffscrni 23,
# mffsl 24. Debian's glibc for 32-bit PowerPC uses them in its double transcendentals (sin, cos,
# sincos, atan2: save the FPSCR and set round-to-nearest); a real 750 executes them as mffs (the
# field is reserved there; tests/targets/ppc_libm_shim.cpp), but qemu-ppc's 750 model raises
# SIGILL. The bench (its setup and the baseline's libm) needs them, so a copy of the ELF is run
# with each one rewritten to the plain mffs of the same register: what the 750 does, one
# instruction for one. Forms that set another rounding mode (floor, ceil) sit behind glibc's
# ISA 3.0 hwcap test, which the 750 fails, so they never execute here.
MFFS_ISA300 = {1, 20, 21, 22, 23, 24}


def ppc_as_750(elf):
    """Copy of elf with the ISA 3.0 mffs forms in executable sections rewritten to mffs."""
    data = bytearray(elf.read_bytes())
    shoff = int.from_bytes(data[0x20:0x24], "big")
    shentsize = int.from_bytes(data[0x2E:0x30], "big")
    shnum = int.from_bytes(data[0x30:0x32], "big")
    patched = []
    for i in range(shnum):
        sh = data[shoff + i * shentsize: shoff + (i + 1) * shentsize]
        flags = int.from_bytes(sh[8:12], "big")
        addr, off, size = (int.from_bytes(sh[k:k + 4], "big") for k in (12, 16, 20))
        if not flags & 0x4:  # SHF_EXECINSTR
            continue
        for o in range(off, off + size - 3, 4):
            w = int.from_bytes(data[o:o + 4], "big")
            if w >> 26 == 63 and (w >> 1) & 0x3FF == 583 and (w >> 16) & 0x1F in MFFS_ISA300:
                data[o:o + 4] = (w & ~(0x3FF << 11)).to_bytes(4, "big")
                patched.append(f"{addr + o - off:#x}:{w:08x}")
    out = elf.with_name(elf.name + ".as750")
    out.write_bytes(bytes(data))
    out.chmod(0o755)
    return out, patched


def symbols(target, elf):
    r = run([TARGETS[target]["nm"], "-S", str(elf)])
    syms = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[3] in ("lfe_perf_begin", "lfe_perf_end", "lfe_perf_spin"):
            addr = int(parts[0], 16)
            if TARGETS[target]["thumb"]:
                addr &= ~1
            syms[parts[3]] = (addr, int(parts[1], 16))
    return syms


def qemu_cmd(target, elf, args, extra):
    if target == "cortex-m7":
        semi = "enable=on,target=native,arg=lfe-perf" + "".join(f",arg={a}" for a in args)
        return ["qemu-system-arm", "-M", "mps2-an500", "-nographic", "-monitor", "none", "-serial", "none",
                "-semihosting-config", semi] + extra + ["-kernel", str(elf)]
    return ["qemu-ppc"] + extra + [str(elf)] + list(args)


def plugin_run(target, elf, plugin, syms, args, counts_path, qemu_opts=()):
    extra = list(qemu_opts) + ["-plugin", f"{plugin},begin={syms['lfe_perf_begin'][0]:#x},end={syms['lfe_perf_end'][0]:#x},"
                        f"out={counts_path}"]
    # A fixed environment: qemu-ppc hands the host's to the guest, whose stack (and the alignment of
    # anything on it) would otherwise move with it.
    r = run(qemu_cmd(target, elf, args, extra), timeout=900, env={"PATH": os.environ.get("PATH", "/usr/bin:/bin")})
    counts = []
    summary = ""
    if counts_path.exists():
        for line in counts_path.read_text().splitlines():
            if line.startswith("#"):
                summary = line
            elif line.strip():
                counts.append(int(line.split()[1]))
    return r, counts, summary


def layout_of(stdout):
    m = re.search(r"^layout (.*)$", stdout, re.M)
    if not m:
        return None
    return [(k, int(v)) for k, v in (kv.split("=") for kv in m.group(1).split())]


def split(counts, layout):
    """Per name: the counts minus the empty intervals' constant; None if inconsistent."""
    if sum(n for _, n in layout) != len(counts):
        return None, None
    parts, i = {}, 0
    for name, n in layout:
        parts[name] = counts[i:i + n]
        i += n
    empty = parts.pop("empty")
    if not empty or len(set(empty)) != 1:
        return None, None
    k = empty[0]
    return {name: [c - k for c in v] for name, v in parts.items()}, k


def stats(values):
    body = values[1:]  # cycle 0: warm-up (no earlier sample), excluded
    mx = max(body)
    top = sorted(range(1, len(values)), key=lambda i: -values[i])[:8]
    return {"cycles": len(body), "mean": round(statistics.fmean(body), 1), "max": mx,
            "max_cycle": body.index(mx) + 1, "min": min(body), "cycle0": values[0],
            "dearest_cycles": [[i, values[i]] for i in top]}


def exactness(target, elf, plugin, syms, out):
    """Plugin difference of two spin intervals against qemu's exec trace of the spin function."""
    res = {}
    spin_addr, spin_size = syms["lfe_perf_spin"]
    for n in (1000, 3000):
        cp = out / f"{target}-spin{n}.counts"
        r, counts, _ = plugin_run(target, elf, plugin, syms, ["spin", str(n)], cp)
        lay = layout_of(r.stdout)
        parts, k = split(counts, lay) if lay else (None, None)
        if r.returncode != 0 or parts is None:
            return {"ok": False, "why": f"spin {n}: plugin run failed"}
        tl = out / f"{target}-spin{n}.trace"
        extra = ["-singlestep", "-d", "exec,nochain", "-dfilter", f"{spin_addr:#x}+{spin_size:#x}", "-D", str(tl)]
        t = run(qemu_cmd(target, elf, ["spin", str(n)], extra), timeout=900)
        traced = sum(1 for line in open(tl) if line.startswith("Trace")) if tl.exists() else -1
        tl.unlink(missing_ok=True)
        if t.returncode != 0 or traced <= 0:
            return {"ok": False, "why": f"spin {n}: trace run failed"}
        res[n] = {"plugin_interval": parts["spin"][0], "empty_raw": k, "trace_spin_insns": traced}
    d_plugin = res[3000]["plugin_interval"] - res[1000]["plugin_interval"]
    d_trace = res[3000]["trace_spin_insns"] - res[1000]["trace_spin_insns"]
    # The interval also holds the call's own setup (argument, branch): the same few instructions
    # for both N.
    setup = {v["plugin_interval"] - v["trace_spin_insns"] for v in res.values()}
    ok = d_plugin == d_trace and d_plugin > 0 and len(setup) == 1 and 0 < min(setup) <= 4
    return {"ok": ok, "plugin_difference": d_plugin, "trace_difference": d_trace,
            "call_setup_insns": sorted(setup), "runs": {str(n): v for n, v in res.items()},
            "how": "lfe-perf spin 1000 / 3000: plugin interval counts vs qemu -singlestep -d exec,nochain "
                   "-dfilter <lfe_perf_spin> executed instructions; the differences must be equal and each "
                   "interval exceed the traced spin by the same call setup (argument + branch)"}


def callgrind_host(out):
    """x86-64: callgrind I refs of lfe-bench step 2000 and 12000, difference quotient."""
    bdir = ROOT / "build" / "host"
    with open(out / "host.perf-build.log", "w") as f:
        if not (bdir / "build.ninja").exists():
            subprocess.run(["cmake", "--preset", "host"], cwd=ROOT, stdout=f, stderr=subprocess.STDOUT)
        r = subprocess.run(["cmake", "--build", str(bdir), "--target", "lfe-bench", "-j2"], cwd=ROOT,
                           stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0 or shutil.which("valgrind") is None:
        return None
    refs = {}
    for n in (2000, 12000):
        r = run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}/callgrind.{n}.out",
                 str(bdir / "bin" / "lfe-bench"), "step", str(n)], timeout=900)
        m = re.search(r"refs:\s+([\d,]+)", r.stderr)
        if r.returncode != 0 or not m:
            return None
        refs[n] = int(m.group(1).replace(",", ""))
        (out / f"callgrind.{n}.out").unlink(missing_ok=True)
    return {"instructions_per_cycle": round((refs[12000] - refs[2000]) / 10000, 1),
            "i_refs": {str(k): v for k, v in refs.items()},
            "command": "for n in 2000 12000; do valgrind --tool=callgrind build/host/bin/lfe-bench step $n; done"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--targets", nargs="*", default=list(TARGETS))
    ap.add_argument("--no-host", action="store_true", help="skip the x86-64 callgrind figure")
    a = ap.parse_args()
    out = ROOT / "build" / "targets"
    out.mkdir(parents=True, exist_ok=True)
    passed = failed = 0

    def note(ok, what):
        nonlocal passed, failed
        if ok:
            passed += 1
        else:
            failed += 1
            log(f"   FAILED: {what}")
        return ok

    t_start = time.time()
    pb = run([str(ROOT / "toolchain" / "qemu-plugin-build.sh"), str(out / "qemu-plugin")])
    plugin = pb.stdout.strip().splitlines()[-1] if pb.returncode == 0 and pb.stdout.strip() else None
    if not note(plugin is not None, "qemu plugin build: " + pb.stderr.strip()[-400:]):
        log(f"{passed} passed, {failed} failed")
        return 1
    perf = {"method": "TCG plugin toolchain/qemu-plugin/lfe_count.c (inline add per executed instruction), "
                      "counts between lfe_perf_begin()/lfe_perf_end(), minus an empty interval; cycle 0 excluded",
            "cycles_per_scenario": a.cycles, "targets": {}}
    for target in a.targets:
        log(f"== {target}")
        elf = build_target(target, out)
        if not note(elf is not None and elf.exists(), f"{target}: build of lfe-perf"):
            continue
        syms = symbols(target, elf)
        if not note(len(syms) == 3, f"{target}: marker symbols in {elf}"):
            continue
        patched = None
        if target == "ppc750":
            elf, patched = ppc_as_750(elf)
            log(f"-- {len(patched)} ISA 3.0 mffs forms run as the 750's mffs (glibc libm; see perf.py)")
        ex = exactness(target, elf, plugin, syms, out)
        note(ex["ok"], f"{target}: exactness check {ex}")
        log(f"-- exactness: spin 3000 - spin 1000 = {ex.get('plugin_difference')} (plugin) vs "
            f"{ex.get('trace_difference')} (qemu exec trace), call setup {ex.get('call_setup_insns')} "
            f"{'ok' if ex['ok'] else 'DIFFER'}")
        cp = out / f"{target}-perf.counts"
        r, counts, summary = plugin_run(target, elf, plugin, syms, ["run", str(a.cycles)], cp)
        (out / f"{target}-perf.stdout").write_text(r.stdout + r.stderr)
        lay = layout_of(r.stdout)
        parts, k = split(counts, lay) if lay else (None, None)
        if not note(parts is not None and all(s in parts for s in SCENARIOS),
                    f"{target}: counts ({len(counts)} intervals, layout {lay}); see {cp}"):
            continue
        note(r.returncode == 0, f"{target}: lfe-perf run checks (see {out.name}/{target}-perf.stdout)")
        # The same run with one instruction per translation block: every interval's count must be
        # the same (the count does not depend on how qemu cuts the code into blocks).
        r1, counts1, _ = plugin_run(target, elf, plugin, syms, ["run", str(a.cycles)],
                                    out / f"{target}-perf.singlestep.counts", ["-singlestep"])
        same_tb = r1.returncode == 0 and counts1 == counts
        note(same_tb, f"{target}: counts with -singlestep differ from the default translation blocks")
        log(f"-- {len(counts1)} intervals with -singlestep (one instruction per TB): "
            f"{'identical' if same_tb else 'DIFFERENT'}")
        ex["singlestep_identical_intervals"] = same_tb
        for line in r.stdout.splitlines():
            if line.split(":")[0] in SCENARIOS + ["runner_stress_tm", "uplink"]:
                log("   " + line)
        sc = {name: stats(parts[name]) for name in SCENARIOS}
        base = re.search(r"max_angle_to_compensator_rad=(\S+)", r.stdout)
        iba = re.search(r"max_iba_difference_rad=(\S+)", r.stdout)
        ipc_mean = sc["nominal"]["mean"]
        entry = {
            "instructions_per_cycle_mean": ipc_mean,
            "instructions_per_cycle_max": sc["stress"]["max"],
            "baseline_instructions_per_cycle_mean": sc["baseline"]["mean"],
            "baseline_shared_harmonics_instructions_per_cycle_mean": sc["baseline_shared"]["mean"],
            "runner_instructions_per_cycle_mean": sc["runner_nominal"]["mean"],
            "runner_instructions_per_cycle_max": sc["runner_stress"]["max"],
            "wall_time_us_at_100mhz": round(ipc_mean / 100.0, 2),
            "wall_time_us_at_100mhz_max": round(sc["stress"]["max"] / 100.0, 2),
            "wall_time_assumption": WALL_ASSUMPTION[target],
            "scenarios": sc,
            "empty_interval_raw": k,
            "baseline_max_angle_to_compensator_rad": float(base.group(1)) if base else None,
            "baseline_max_iba_difference_rad": float(iba.group(1)) if iba else None,
            "exactness": ex,
            "ppc_mffs_rewritten": patched,
            "plugin_summary": summary,
            "bench_output": [l for l in r.stdout.splitlines() if not l.startswith("layout")],
        }
        perf["targets"][target] = entry
    if not a.no_host:
        log("== x86-64 (host, callgrind)")
        cg = callgrind_host(out)
        if note(cg is not None, "host callgrind of lfe-bench step"):
            perf["x86_64_callgrind_instructions_per_cycle"] = cg["instructions_per_cycle"]
            perf["x86_64_callgrind"] = cg
            log(f"   {cg['instructions_per_cycle']} instructions per cycle (I refs {cg['i_refs']})")
    perf["runtime_s"] = round(time.time() - t_start, 1)
    (out / "perf.json").write_text(json.dumps(perf, indent=2) + "\n")

    rp = out / "report.json"
    report = json.loads(rp.read_text()) if rp.exists() else {}
    for target, e in perf["targets"].items():
        r = report.setdefault(target, {})
        for key in ("instructions_per_cycle_mean", "instructions_per_cycle_max",
                    "baseline_instructions_per_cycle_mean", "baseline_shared_harmonics_instructions_per_cycle_mean", "runner_instructions_per_cycle_mean",
                    "runner_instructions_per_cycle_max", "wall_time_us_at_100mhz", "wall_time_us_at_100mhz_max",
                    "wall_time_assumption"):
            r[key] = e[key]
        r["perf_details"] = "perf.json"
    report.pop("x86_64_callgrind_instructions_per_cycle", None)  # an earlier version's top-level key
    if "x86_64_callgrind_instructions_per_cycle" in perf:
        report["x86-64"] = {"x86_64_callgrind_instructions_per_cycle": perf["x86_64_callgrind_instructions_per_cycle"],
                            "command": perf["x86_64_callgrind"]["command"]}
    rp.write_text(json.dumps(report, indent=2) + "\n")

    log("")
    log(f"{'instructions per cycle':<34}" + "".join(f"{t:>22}" for t in perf["targets"]))
    rows = [("nominal mean", "nominal", "mean"), ("nominal max (cycle)", "nominal", "max"),
            ("stress mean", "stress", "mean"), ("stress max (cycle)", "stress", "max"),
            ("stress min", "stress", "min"), ("baseline mean", "baseline", "mean"),
            ("baseline max (cycle)", "baseline", "max"),
            ("baseline, harmonics shared, mean", "baseline_shared", "mean"),
            ("runner (decode+TM) nominal mean", "runner_nominal", "mean"),
            ("runner (decode+TM) stress max", "runner_stress", "max")]
    for label, s, f in rows:
        cells = []
        for t, e in perf["targets"].items():
            v = e["scenarios"][s][f]
            if f == "max":
                v = f"{v} ({e['scenarios'][s]['max_cycle']})"
            cells.append(f"{v:>22}")
        log(f"{label:<34}" + "".join(cells))
    for t, e in perf["targets"].items():
        log(f"{t} stress, dearest cycles [cycle, instructions]: {e['scenarios']['stress']['dearest_cycles'][:5]}")
    log(f"{'us at 100 MHz, IPC 1 (nominal)':<34}" +
        "".join(f"{e['wall_time_us_at_100mhz']:>22}" for e in perf["targets"].values()))
    if "x86_64_callgrind_instructions_per_cycle" in perf:
        log(f"x86-64 callgrind (lfe-bench step, difference quotient): {perf['x86_64_callgrind_instructions_per_cycle']}")
    log(f"written: {out.relative_to(ROOT)}/perf.json, report.json ({perf['runtime_s']} s)")
    log(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
