#!/usr/bin/env python3
"""Where a bare-metal image's instructions go, exactly: runs it under QEMU's execution trace
(-d in_asm,exec,nochain) and gives every executed translation block's instructions to the function
it starts in and to the op it runs in (the image's marks, bench/target/profile_marks.hpp).

The trace names each executed block's start and function. Its size comes from the block's
disassembly (in_asm), printed when QEMU translates it, just before it first runs; the size is
counted from the encodings the disassembly prints, not from its lines, because QEMU's
disassembler does not know Helium: it splits an MVE instruction in two and can then misread what
follows.

The traced run is not the counted one. Under -icount QEMU gives a block up at its start when the
block does not fit in what is left of the instruction budget, which it refills every 65,535
instructions; the trace has already named the block, so a traced -icount run counts about one
block too many per refill (0.1% more than the board counter on the Cortex-M55). So the image runs
traced without -icount, and once more untraced with -icount shift=0, where its instruction counter
counts each segment exactly (bench/target/instruction_counter.hpp); this script fails (exit 1)
unless the trace and the counter agree to within --tolerance.

  target_profile.py --elf IMAGE --isa thumb|a64 [--top N] [--tolerance F] -- EMULATOR ARGS...
  (EMULATOR ARGS: the board's command up to its -kernel; the image is appended)
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile
import threading

TRACE = re.compile(r"^Trace \d+: (\S+) \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] ?(.*)$")
DISASSEMBLY = re.compile(r"^0x([0-9a-f]+):  ((?:[0-9a-f]{4}|[0-9a-f]{8})(?: [0-9a-f]{4})?)(?:  |$)")
SEGMENT_LINE = re.compile(r"^profile segment (\S+) counted (\d+)$")
OP_LINE = re.compile(r"^profile op (\S+) (\d+) flops (\d+)$")
SEGMENT_BEGIN = "_ZN9trajmicro6target21profile_segment_beginEv"
SEGMENT_END = "_ZN9trajmicro6target19profile_segment_endEv"
OP_MARK = re.compile(r"^_ZN9trajmicro6target(13op_mark_begin|11op_mark_end)ILi(\d+)EEEvv$")
OUTSIDE_OPS = -1


def instruction_count(isa, units):
    """Instructions in a block's code: its encodings in order (A64: 32-bit words; Thumb: halfwords)."""
    if isa == "a64":
        return len(units)
    count, i = 0, 0
    while i < len(units):
        # Thumb: a first halfword with 0b11101, 0b11110 or 0b11111 in its top bits starts a 32-bit one.
        i += 2 if (units[i] >> 11) >= 0b11101 else 1
        count += 1
    return count


class Profile:
    """Per segment: instructions by (op, function). Fed the trace line by line."""

    def __init__(self, isa):
        self.isa = isa
        self.segments = []  # one Counter per segment, keyed by (op, mangled function)
        self.current = None
        self.op = OUTSIDE_OPS
        self.block_size = {}  # translated block (QEMU's host pointer) -> guest instructions
        self.size_by_start = {}  # a block's start -> its latest translation's size (fallback)
        self.pending_start = None
        self.pending_code = []  # the encodings of the block being read, as the disassembly prints them
        self.unmatched = 0  # executed blocks whose size had to come from the fallback

    def feed(self, line):
        if line.startswith("0x"):
            m = DISASSEMBLY.match(line)
            if not m:
                return
            if not self.pending_code:
                self.pending_start = int(m.group(1), 16)
            self.pending_code.extend(int(unit, 16) for unit in m.group(2).split())
        elif line.startswith("Trace"):
            m = TRACE.match(line)
            if not m:
                return
            block, start, function = m.group(1), int(m.group(2), 16), m.group(3).strip()
            if self.pending_code:
                size = instruction_count(self.isa, self.pending_code)
                self.size_by_start[self.pending_start] = size
                if start == self.pending_start:
                    self.block_size[block] = size
                self.pending_code = []
            size = self.block_size.get(block)
            if size is None:
                self.unmatched += 1
                size = self.size_by_start[start]
            self.account(function, size)

    def account(self, function, size):
        if function == SEGMENT_BEGIN:
            self.current = collections.Counter()
            self.segments.append(self.current)
            self.op = OUTSIDE_OPS
            return
        if function == SEGMENT_END:
            self.current = None
            return
        mark = OP_MARK.match(function)
        if mark:
            self.op = int(mark.group(2)) if mark.group(1).endswith("begin") else OUTSIDE_OPS
            return
        if self.current is not None:
            self.current[(self.op, function)] += size


def demangle(names):
    names = sorted(set(names))
    out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True, check=True).stdout
    return dict(zip(names, out.splitlines()))


def short(name, width=100):
    """The name without its argument lists, which say little here."""
    name = name.replace("(anonymous namespace)", "{anonymous}")
    out, depth = [], 0
    for c in name:
        depth += c == "("
        if depth == 0:
            out.append(c)
        depth -= c == ")" and depth > 0
    name = "".join(out).replace("{anonymous}", "(anonymous namespace)")
    name = re.sub(r"^[\w:<>]+[ *&]+(?=trajmicro::)", "", name)  # a template's return type
    return name if len(name) <= width else name[: width - 3] + "..."


def report(label, counts, counted, op_flops, top, readable):
    total = sum(counts.values())
    print(f"=== {label}: {total:,} instructions traced, {counted:,} counted by the board's counter ===")
    by_op = collections.Counter()
    by_function = collections.Counter()
    function_ops = collections.defaultdict(collections.Counter)
    for (op, function), n in counts.items():
        by_op[op] += n
        by_function[function] += n
        function_ops[function][op] += n
    print(f"{'op':>8} {'instructions':>14} {'share':>7} {'MFLOP':>8} {'per FLOP':>9}")
    for op in sorted(by_op):
        flops = op_flops.get(op, 0)
        per_flop = f"{by_op[op] / flops:9.2f}" if flops else f"{'':9}"
        name = "outside" if op == OUTSIDE_OPS else str(op)
        print(f"{name:>8} {by_op[op]:14,} {100 * by_op[op] / total:6.1f}% {flops / 1e6:8.2f} {per_flop}")
    print(f"{'instructions':>14} {'share':>7}  function (by op)")
    for function, n in by_function.most_common(top):
        ops = ", ".join(f"{'-' if op == OUTSIDE_OPS else op}: {k:,}" for op, k in function_ops[function].most_common(4))
        print(f"{n:14,} {100 * n / total:6.1f}%  {short(readable[function])}  ({ops})")
    rest = total - sum(n for _, n in by_function.most_common(top))
    if rest:
        print(f"{rest:14,} {100 * rest / total:6.1f}%  ({len(by_function) - top} other functions)")
    return total


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--elf", required=True)
    parser.add_argument("--isa", choices=("thumb", "a64"), required=True)
    parser.add_argument("--top", type=int, default=15, help="functions listed per segment")
    parser.add_argument("--tolerance", type=float, default=0.001, help="largest relative trace/counter gap")
    parser.add_argument("emulator", nargs="+")
    args = parser.parse_args(argv)

    counted_run = subprocess.run(args.emulator[:1] + ["-icount", "shift=0"] + args.emulator[1:] + [args.elf],
                                 stdin=subprocess.DEVNULL, capture_output=True, text=True)
    output = counted_run.stdout + counted_run.stderr
    if counted_run.returncode != 0 or "done" not in output:
        print(output)
        print(f"target_profile: the image failed (exit {counted_run.returncode})", file=sys.stderr)
        return 1

    profile = Profile(args.isa)
    with tempfile.TemporaryDirectory() as tmp:
        fifo = os.path.join(tmp, "trace")
        os.mkfifo(fifo)
        command = args.emulator + [args.elf, "-d", "in_asm,exec,nochain", "-D", fifo]
        emulator = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # Opening the fifo waits for QEMU to open it; should QEMU exit first, open it here instead.
        watchdog = threading.Timer(60, lambda: emulator.poll() is not None and open(fifo, "w").close())
        watchdog.start()
        with open(fifo, errors="replace") as trace:
            for line in trace:
                profile.feed(line)
        watchdog.cancel()
        if emulator.wait() != 0:
            print(f"target_profile: the traced image failed (exit {emulator.returncode})", file=sys.stderr)
            return 1

    labels, counted, op_flops = [], {}, collections.defaultdict(dict)
    for line in output.splitlines():
        if m := SEGMENT_LINE.match(line):
            labels.append(m.group(1))
            counted[m.group(1)] = int(m.group(2))
        elif m := OP_LINE.match(line):
            op_flops[m.group(1)][int(m.group(2))] = int(m.group(3))
    if len(labels) != len(profile.segments):
        print(f"target_profile: {len(profile.segments)} segments traced, {len(labels)} reported", file=sys.stderr)
        return 1
    readable = demangle(function for segment in profile.segments for _, function in segment)
    ok = True
    for label, counts in zip(labels, profile.segments):
        total = report(label, counts, counted[label], op_flops[label], args.top, readable)
        gap = abs(total - counted[label]) / max(counted[label], 1)
        if gap > args.tolerance:
            print(f"target_profile: {label}: the trace and the counter differ by {100 * gap:.3f}%", file=sys.stderr)
            ok = False
        print()
    if profile.unmatched:
        print(f"({profile.unmatched} block executions sized from their start's latest translation)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
