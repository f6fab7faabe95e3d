#!/usr/bin/env python3
"""Leads for store-forwarding stalls in a build: loads from the stack (rbp/rsp-relative) that read
bytes a recent narrower or offset store wrote, so the load cannot take them forwarded and waits
for the store to reach the cache. GCC makes these when it spills a 32-bit value and reloads it as
64 bits, or builds a vector from scalar stores and reads it back whole; each costs a stall every
time the code runs. Two such spots were 8% of the full-screen pass and 2% of the PBR frame
(docs/architecture.md, "Store forwarding").

The scan is a heuristic over objdump's text in address order: a store and a later load within
--window instructions of it, on the same base register, whose byte ranges overlap without the
store holding the whole load. Branches are not followed, so some leads are stores and loads on
different paths (false), and stores reached through a jump back are missed. With perf data, each
lead is ranked by the samples on the load and the two instructions after it (where a stall's
samples land); without it, by function and address.

  python3 tools/forwarding-leads.py BINARY [--perf perf.data] [--match TEXT] [--all-clones]
      [--window N] [--top N]

By default only the x86-64-v4 clones are scanned (the ones this machine runs). Source lines come
from addr2line where the binary has debug information (a RelWithDebInfo or -g build)."""
import argparse
import re
import subprocess
from collections import defaultdict

MEM = re.compile(r'^(-?0x[0-9a-f]+)?\((%r[bs]p)\)$')
SUFFIX_WIDTH = {'b': 1, 'w': 2, 'l': 4, 'q': 8}


def reg_width(reg):
    r = reg.lstrip('%')
    if r.startswith(('zmm', 'ymm', 'xmm')):
        return {'z': 64, 'y': 32, 'x': 16}[r[0]]
    if re.fullmatch(r'r\d+d|e[a-z]{2}', r):
        return 4
    if re.fullmatch(r'r\d+w|[a-d]x|[sd]i|[sb]p', r):
        return 2
    if re.fullmatch(r'r\d+b|[a-d]l|[sd]il|[a-d]h', r):
        return 1
    if r.startswith('r'):
        return 8
    return None


def access_width(op, reg):
    """Bytes an instruction moves to or from memory, or None where this scan cannot tell."""
    if op.startswith(('movzb', 'movsb', 'vpbroadcastb')):
        return 1
    if op.startswith(('movzw', 'movsw', 'vpbroadcastw')):
        return 2
    if op in ('movslq', 'vpbroadcastd', 'vbroadcastss', 'vmovd', 'movd', 'vmovss', 'movss'):
        return 4
    if op in ('vpbroadcastq', 'vbroadcastsd', 'vmovsd', 'movsd') or (op in ('vmovq', 'movq') and reg
                                                                      and reg.startswith('%xmm')):
        return 8
    if re.search(r'(ss|sd)$', op):  # scalar arithmetic with a memory operand
        return 4 if op.endswith('ss') else 8
    if op.startswith(('vcvt', 'vpmovzx', 'vpmovsx', 'vinsert', 'vpinsr', 'vextract', 'vpextr')):
        return None
    if reg and reg.startswith('%'):
        return reg_width(reg)
    if op[-1] in SUFFIX_WIDTH and op[:-1] in ('mov', 'add', 'sub', 'or', 'and', 'xor', 'inc',
                                                'dec', 'cmp'):
        return SUFFIX_WIDTH[op[-1]]
    return None


def offset(text):
    if not text:
        return 0
    return -int(text[1:], 16) if text.startswith('-') else int(text, 16)


def functions(binary):
    out = subprocess.run(['objdump', '-d', '--no-show-raw-insn', binary], capture_output=True,
                         text=True, check=True).stdout
    name, body = None, []
    for line in out.splitlines():
        m = re.match(r'^([0-9a-f]+) <(.*)>:', line)
        if m:
            if name:
                yield name, body
            name, body = m.group(2), []
            continue
        m = re.match(r'\s+([0-9a-f]+):\s+(\S+)\s*(.*)', line)
        if m and name:
            body.append((int(m.group(1), 16), m.group(2), m.group(3).split('#')[0].strip()))
    if name:
        yield name, body


def perf_samples(binary, data):
    """Samples per address of the binary (file addresses, so PIE load offsets are undone)."""
    base = None
    events = subprocess.run(['perf', 'script', '-i', data, '--show-mmap-events'],
                            capture_output=True, text=True).stdout
    for line in events.splitlines():
        m = re.search(r'\[0x([0-9a-f]+)\(0x[0-9a-f]+\) @ 0x([0-9a-f]+) .*r-xp (\S+)', line)
        if m and m.group(3).endswith(binary.split('/')[-1]):
            base = int(m.group(1), 16) - int(m.group(2), 16)
            break
    counts = defaultdict(int)
    if base is None:
        return counts
    ips = subprocess.run(['perf', 'script', '-i', data, '-F', 'ip,dso'], capture_output=True,
                         text=True).stdout
    for line in ips.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].strip('()').endswith(binary.split('/')[-1]):
            counts[int(parts[0], 16) - base] += 1
    return counts


def leads(name, body, window):
    stores = []  # (index, base register, offset, width)
    for i, (address, op, args) in enumerate(body):
        if op.startswith(('call', 'ret', 'j')):
            continue
        parts = [p for p in re.split(r',(?![^()]*\))', args) if p]
        if len(parts) < 2 or '{' in args:
            continue
        src, dst = parts[0], parts[-1]
        to_mem, from_mem = MEM.match(dst), MEM.match(src)
        if to_mem and not op.startswith(('cmp', 'test', 'lea', 'prefetch', 'nop')):
            width = access_width(op, src if src.startswith('%') else None)
            if width:
                stores.append((i, to_mem.group(2), offset(to_mem.group(1)), width))
        if from_mem and not op.startswith(('lea', 'prefetch', 'nop')):
            width = access_width(op, dst if dst.startswith('%') else None)
            if not width:
                continue
            reg, off = from_mem.group(2), offset(from_mem.group(1))
            for j, sreg, soff, swidth in reversed(stores):
                if i - j > window:
                    break
                if sreg != reg or not (soff < off + width and off < soff + swidth):
                    continue
                if not (soff <= off and off + width <= soff + swidth):
                    yield i, j, width, swidth
                break


def source_line(binary, address):
    out = subprocess.run(['addr2line', '-e', binary, '-i', hex(address)], capture_output=True,
                         text=True).stdout.split('\n')
    return ' <- '.join(l for l in out[:2] if l and not l.startswith('??'))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('binary')
    ap.add_argument('--perf', help='perf.data recorded from this binary (ranks the leads)')
    ap.add_argument('--match', default='', help='only functions whose symbol contains this')
    ap.add_argument('--all-clones', action='store_true', help='not only the x86-64-v4 clones')
    ap.add_argument('--window', type=int, default=64, help='instructions from store to load')
    ap.add_argument('--top', type=int, default=25)
    a = ap.parse_args()
    samples = perf_samples(a.binary, a.perf) if a.perf else {}
    found = []
    for name, body in functions(a.binary):
        if a.match not in name or (not a.all_clones and 'arch_x86_64_v4' not in name):
            continue
        for i, j, width, swidth in leads(name, body, a.window):
            hits = sum(samples.get(body[k][0], 0) for k in range(i, min(i + 3, len(body))))
            found.append((hits, name, body[i], body[j], width, swidth))
    found.sort(key=lambda f: (-f[0], f[1], f[2][0]))
    total = sum(samples.values())
    for hits, name, load, store, width, swidth in found[:a.top]:
        demangled = subprocess.run(['c++filt', name], capture_output=True, text=True).stdout
        share = f'{100.0 * hits / total:5.2f}% ' if total else ''
        print(f'{share}{demangled.strip()[:100]}')
        print(f'    {load[0]:x}: {load[1]} {load[2]}  ({width} bytes) after {store[0]:x}: '
              f'{store[1]} {store[2]}  ({swidth} bytes)')
        line = source_line(a.binary, load[0])
        if line:
            print(f'    {line}')
    print(f'{len(found)} leads')


if __name__ == '__main__':
    main()
