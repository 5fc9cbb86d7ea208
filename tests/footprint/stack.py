#!/usr/bin/python3
"""stack.py - worst-case stack of every public vvs_* function, from gcc's
-fstack-usage / -fcallgraph-info=su output (.ci files, VCG syntax).

    stack.py LABEL=DIR [LABEL=DIR ...]

Each DIR holds the .ci files of one build of the core (searched
recursively).  For each public function (a defined global whose name
starts with vvs_ but not vvs__) the script walks the call graph and adds
the frames of the deepest path.  A frame gcc calls "dynamic" (alloca, VLA)
is marked '*'; a cycle (recursion) makes the bound unknown ('rec').  Calls
that leave the core (libm, memcpy/memset) are counted as 0 bytes and listed
below the table: their own frames come on top (the firmware example
measures the whole, libm included, by painting the stack).

Output: one row per function, one column per LABEL, bytes.

    stack.py --value FUNC DIR

prints the worst-case bytes of FUNC alone (for budget checks).
"""
import os
import re
import sys

NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]*)"\s*label:\s*"([^"]*)"')
EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]*)"\s*targetname:\s*"([^"]*)"')
SIZE = re.compile(r'\\n(\d+) bytes \(([^)]*)\)')


def load(directory):
    """-> (frames {title: (bytes, qualifier)}, calls {title: set(titles)})"""
    frames, calls = {}, {}
    for root, _, files in os.walk(directory):
        for name in sorted(files):
            if not name.endswith('.ci'):
                continue
            with open(os.path.join(root, name), encoding='utf-8', errors='replace') as f:
                text = f.read()
            for title, label in NODE.findall(text):
                m = SIZE.search(label)
                if m:
                    frames[title] = (int(m.group(1)), m.group(2))
            for src, dst in EDGE.findall(text):
                calls.setdefault(src, set()).add(dst)
    return frames, calls


def worst(frames, calls):
    """-> {title: (bytes, flags, path)} for every defined function"""
    memo, external = {}, set()
    active = set()

    def visit(t):
        if t in memo:
            return memo[t]
        if t not in frames:
            external.add(t)
            return (0, '', [t])
        if t in active:
            return (0, 'rec', [t])
        active.add(t)
        own, qual = frames[t]
        flags = '*' if 'dynamic' in qual and 'bounded' not in qual else ''
        best = (0, '', [])
        for c in sorted(calls.get(t, ())):
            sub = visit(c)
            if 'rec' in sub[1]:
                flags = 'rec'
            if sub[0] > best[0]:
                best = sub
        if '*' in best[1] and flags != 'rec':
            flags = '*'
        active.discard(t)
        r = (own + best[0], flags, [t] + best[2])
        memo[t] = r
        return r

    for t in frames:
        visit(t)
    return memo, external


def public(title):
    return ':' not in title and title.startswith('vvs_') and not title.startswith('vvs__')


def short(title):
    return title.rsplit(':', 1)[-1]


def main(argv):
    if len(argv) == 4 and argv[1] == '--value':
        frames, calls = load(argv[3])
        memo, _ = worst(frames, calls)
        if argv[2] not in memo or memo[argv[2]][1] == 'rec':
            sys.stderr.write('stack.py: no bound for %s\n' % argv[2])
            return 1
        print(memo[argv[2]][0])
        return 0
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    builds = []
    for arg in argv[1:]:
        label, _, directory = arg.partition('=')
        frames, calls = load(directory)
        if not frames:
            sys.stderr.write('stack.py: no .ci files with stack usage under %s\n' % directory)
            return 1
        memo, ext = worst(frames, calls)
        builds.append((label, memo, ext, frames))
    names = sorted({t for _, memo, _, _ in builds for t in memo if public(t)})
    width = max(len(n) for n in names)
    col = max(10, max(len(b[0]) for b in builds) + 1)
    print('worst-case stack per public function, bytes (call graph of gcc '
          '-fstack-usage/-fcallgraph-info=su; libm/libc frames not included)')
    print('%-*s' % (width, 'function') + ''.join('%*s' % (col, b[0]) for b in builds))
    for n in names:
        cells = []
        for _, memo, _, _ in builds:
            if n in memo:
                b, flags, _ = memo[n]
                cells.append('%*s' % (col, ('rec' if flags == 'rec' else str(b) + flags)))
            else:
                cells.append('%*s' % (col, '-'))
        print('%-*s' % (width, n) + ''.join(cells))
    for label, memo, ext, frames in builds:
        deepest = max((n for n in names if n in memo), key=lambda n: memo[n][0])
        for n in sorted({deepest, 'vvs_pose_solve'} & set(memo)):
            print('%s: %s: %s' % (label, n, ' > '.join(
                '%s %d' % (short(t), frames.get(t, (0, ''))[0]) for t in memo[n][2])))
        print('%s: calls out of the core (frames not counted): %s' % (label, ' '.join(sorted(ext))))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
