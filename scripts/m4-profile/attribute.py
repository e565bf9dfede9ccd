#!/usr/bin/env python3
"""Attributes the instructions QEMU executed inside the firmware's `tick` to zmp source lines.

Usage: attribute.py ELF QEMU_LOG OUT_DIR TOP SKIP  (called by scripts/m4-profile/run;
SKIP ticks are executed before counting starts)

The log holds `in_asm` blocks (each translated block's instructions, once per translation) and
`exec` lines (one per execution of a block, with its start address; `nochain` makes that
exhaustive). A block's execution counts each of its instructions once. Counting starts when a
block at the entry of `tick` runs and stops at the first block back in the caller, so the
callees of `tick` (sin/cos, memcpy, out-of-line detector parts) are included and nothing else.
"""
import collections
import re
import subprocess
import sys

elf, log, out, top, skip = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])


def symbols():
    """(start, end, name) of every function symbol, demangled."""
    text = subprocess.run(["arm-none-eabi-nm", "-S", "-C", "--defined-only", elf],
                          capture_output=True, text=True, check=True).stdout
    syms = []
    for line in text.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2] in "tTwW":
            start, size = int(parts[0], 16) & ~1, int(parts[1], 16)
            syms.append((start, start + size, parts[3]))
    return sorted(syms)


syms = symbols()
tick = next(s for s in syms if s[2].endswith("::tick") and "firmware" in s[2])


def function_of(addr):
    for start, end, name in syms:
        if start <= addr < end:
            return name
    return "?"


blocks = {}  # start pc -> [instruction addresses]
insn_text = {}
current = None
exec_re = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
asm_re = re.compile(r"^0x([0-9a-f]+):\s+(.*)$")
counts = collections.Counter()
inside = False
ticks = 0
with open(log, errors="replace") as f:
    for line in f:
        m = exec_re.match(line)
        if m:
            current = None
            pc = int(m.group(1), 16)
            if pc == tick[0]:
                skip -= 1
                inside = skip < 0
                ticks += inside
            elif inside and not (tick[0] <= pc < tick[1]) and function_of(pc).endswith(
                "__cortex_m_rt_main"
            ):
                inside = False
            if inside:
                for a in blocks.get(pc, ()):
                    counts[a] += 1
            continue
        if line.startswith("IN:"):
            current = None
            continue
        m = asm_re.match(line)
        if m:
            a = int(m.group(1), 16)
            if current is None:
                current = a
                blocks[a] = []
            blocks[current].append(a)
            insn_text[a] = m.group(2).strip()

if ticks == 0:
    sys.exit("no tick executed: is `tick` inline(never) in the firmware?")
addrs = sorted(counts)
# -a prints each address before its (function, file:line) pairs, innermost inlined first.
a2l = subprocess.run(
    ["arm-none-eabi-addr2line", "-e", elf, "-a", "-f", "-C", "-i"] + [hex(a) for a in addrs],
    capture_output=True, text=True, check=True).stdout.splitlines()
where = {}
cur = None
frames = []
for line in a2l + ["0xffffffff"]:
    if re.match(r"^0x[0-9a-f]+$", line):
        if cur is not None:
            where[cur] = frames
        cur, frames = int(line, 16), []
    else:
        frames.append(line)
by_line = collections.Counter()
by_fn = collections.Counter()
by_file = collections.Counter()
short = lambda p: re.sub(r"^.*?/(crates|examples)/", r"\1/", p)
for a in addrs:
    fr = where.get(a, [])
    pairs = [(fr[j], fr[j + 1]) for j in range(0, len(fr) - 1, 2)]
    # innermost zmp frame
    zmp = [(fn, loc) for fn, loc in pairs if "/crates/zmp-core/" in loc or "firmware-m4" in loc]
    fn, loc = zmp[0] if zmp else (pairs[0] if pairs else ("?", "?"))
    loc = short(loc.split(" (")[0])
    by_line[loc] += counts[a]
    by_fn[fn if zmp else function_of(a)] += counts[a]
    by_file[loc.rsplit(":", 1)[0]] += counts[a]
total = sum(counts.values())


def table(c, path, title):
    with open(path, "w") as f:
        f.write(f"{title}: {total / ticks:.1f} instructions per tick over {ticks} ticks\n")
        for k, v in c.most_common():
            f.write(f"{v / ticks:8.1f}  {k}\n")
    print(f"\n{title} (top {top}; all in {path}):")
    for k, v in c.most_common(top):
        print(f"{v / ticks:8.1f}  {k}")


print(f"\n{total / ticks:.1f} instructions per tick (all {ticks} ticks, both paths)")
table(by_file, f"{out}/files.txt", "per file")
table(by_fn, f"{out}/functions.txt", "per innermost zmp function")
table(by_line, f"{out}/lines.txt", "per source line")
with open(f"{out}/tick.txt", "w") as f:
    for a in addrs:
        fr = where.get(a, [])
        loc = short(fr[1].split(" (")[0]) if len(fr) > 1 else "?"
        f.write(f"{a:08x} {counts[a] / ticks:6.2f}  {insn_text.get(a, ''):40s} {loc}\n")
