#!/usr/bin/env python3
"""Footprint of one generated model in a linked bare-metal image (issue 5).

Flash: weights (the model's const w_* arrays), the goal database (a goal-conditioned model's
kGoal*Table arrays; 0 for the others), trajmicro code (functions of the trajmicro namespaces and
the model's C entry points), everything else (startup, C library, printf).
RAM: the arena (footprint_workspace), other static data (.data + .bss besides the arena: the
prediction, the scene, C library state). Stack: the high-water mark the image measures on the
board (painted at reset), and the .su frames of forward_into -> run_forward -> deepest kernel ->
deepest Helium kernel (Cortex-M55) -> its deepest helper -> deepest deterministic-math function, a static estimate of
the same chain.

With --expected, fails (exit 1) if a number exceeds its committed value by more than --tolerance
(default 3 %), or if the committed entry is missing; prints the row either way.

  footprint.py --elf E --nm NM --size SIZE --su-dir D [--su-dir D ...] --key K
               [--expected F.json] -- EMULATOR ARGS...   (the image is appended)
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

FLASH_SECTIONS = (".vectors", ".text", ".ARM.extab", ".ARM.exidx", ".preinit_array", ".init_array", ".fini_array", ".data")
RAM_SECTIONS = (".data", ".bss")
# A demangled function of the trajmicro namespaces; a template's name starts with its return type.
TRAJMICRO_FUNCTION = r"^(?:[\w:]+[ *&]+)?trajmicro::"


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def section_sizes(size_tool, elf):
    sizes = {}
    for line in run([size_tool, "-A", elf]).splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def symbols(nm_tool, elf):
    """(demangled name, type letter, size) of every sized symbol."""
    out = []
    for line in run([nm_tool, "-C", "-S", elf]).splitlines():
        m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) (\w) (.*)$", line)
        if m:
            out.append((m.group(3), m.group(2), int(m.group(1), 16)))
    return out


def su_frames(dirs):
    """Function name (as GCC writes it in .su files) -> largest frame in bytes."""
    frames = {}
    for d in dirs:
        for su in pathlib.Path(d).rglob("*.su"):
            for line in su.read_text().splitlines():
                parts = line.split("\t")
                if len(parts) >= 2 and parts[1].isdigit():
                    # file:line:column:function, where the function's own name has "::" in it
                    name = parts[0].split(":", 3)[-1]
                    frames[name] = max(frames.get(name, 0), int(parts[1]))
    return frames


def static_stack(frames):
    def largest(pattern):
        hits = [v for k, v in frames.items() if re.search(pattern, k)]
        return max(hits) if hits else 0
    # A fast kernel may call its Helium version first (Cortex-M55; 0 elsewhere), which may call one of
    # its file's own helpers.
    return (largest(r"forward_into") + largest(r"run_forward") + largest(r"kernels::(fast|ref)::") +
            largest(r"kernels::helium::(?!\{anonymous\})") + largest(r"kernels::helium::\{anonymous\}::") +
            largest(r"\bdet::"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--su-dir", action="append", default=[])
    ap.add_argument("--key", required=True, help="entry name in the expected file, e.g. mcsgcn_official_32")
    ap.add_argument("--expected")
    ap.add_argument("--tolerance", type=float, default=0.03)
    ap.add_argument("emulator", nargs=argparse.REMAINDER)
    args = ap.parse_args()

    sections = section_sizes(args.size, args.elf)
    syms = symbols(args.nm, args.elf)
    flash = sum(sections.get(s, 0) for s in FLASH_SECTIONS)
    weight_symbol, goal_symbol = r"::w_\w+$", r"::kGoal\w+Table$"
    weights = sum(size for name, _, size in syms if re.search(weight_symbol, name))
    goal_database = sum(size for name, _, size in syms if re.search(goal_symbol, name))
    # (Weights and tables count as text symbols too: the linker script puts .rodata in .text.)
    code = sum(size for name, kind, size in syms
               if kind in "tTW" and not re.search(weight_symbol, name) and not re.search(goal_symbol, name) and
               (re.match(TRAJMICRO_FUNCTION, name) or re.match(r"^\w+_(predict|sample)$", name)))
    arena = sum(size for name, _, size in syms if name == "footprint_workspace")
    static_ram = sum(sections.get(s, 0) for s in RAM_SECTIONS)

    emulator = [a for a in args.emulator if a != "--"]
    run_out = subprocess.run(emulator + [args.elf], capture_output=True, text=True, timeout=600)
    m = re.search(r"stack high-water (\d+) bytes", run_out.stdout)
    if run_out.returncode != 0 or not m or "status ok" not in run_out.stdout:
        print(f"{args.key}: the image failed (exit {run_out.returncode}):\n{run_out.stdout}{run_out.stderr}")
        return 1
    row = {
        "flash_bytes": flash,
        "weights_bytes": weights,
        "goal_database_bytes": goal_database,
        "trajmicro_code_bytes": code,
        "other_flash_bytes": flash - weights - goal_database - code,
        "arena_bytes": arena,
        "other_static_ram_bytes": static_ram - arena,
        "stack_measured_bytes": int(m.group(1)),
        "stack_su_chain_bytes": static_stack(su_frames(args.su_dir)),
    }
    print(f"footprint {args.key} " + json.dumps(row))
    if not args.expected:
        return 0
    expected = json.loads(pathlib.Path(args.expected).read_text()).get(args.key)
    if expected is None:
        print(f"no committed entry '{args.key}' in {args.expected}")
        return 1
    failed = False
    for field, value in row.items():
        limit = expected.get(field)
        if limit is None:
            print(f"  {field}: no committed value")
            failed = True
        elif value > limit * (1.0 + args.tolerance):
            print(f"  {field}: {value} grew more than {args.tolerance:.0%} over the committed {limit}")
            failed = True
    if not failed:
        print("footprint within the committed values")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
