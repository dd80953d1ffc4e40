#!/usr/bin/env python3
"""Compares the library graph the build has (build/layers.txt, written by
cmake/HilsimHelpers.cmake) with the one docs/architecture.md documents (the
```layers block), prints the actual graph, and fails on any difference.

usage: check_layers.py BUILD/layers.txt docs/architecture.md
"""
import re
import sys


def parse(lines):
    graph = {}
    for line in lines:
        line = line.strip()
        if not line or line.startswith('#'):
            continue
        name, _, deps = line.partition(':')
        graph[name.strip()] = set(deps.split())
    return graph


def documented(markdown):
    m = re.search(r'```layers\n(.*?)```', markdown, re.S)
    if not m:
        sys.exit('check_layers: no ```layers block in the architecture page')
    return parse(m.group(1).splitlines())


def cycles(graph):
    seen, stack, found = set(), [], []

    def visit(n):
        if n in stack:
            found.append(stack[stack.index(n):] + [n])
            return
        if n in seen:
            return
        seen.add(n)
        stack.append(n)
        for d in sorted(graph.get(n, ())):
            visit(d)
        stack.pop()

    for n in sorted(graph):
        visit(n)
    return found


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        actual = parse(f.readlines())
    with open(sys.argv[2]) as f:
        doc = documented(f.read())
    print('library graph as built (direct hilsim dependencies):')
    for name in sorted(actual):
        print(f'  {name}: {" ".join(sorted(actual[name])) or "-"}')
    problems = []
    for name in sorted(set(actual) | set(doc)):
        if name not in doc:
            problems.append(f'{name}: built but not documented')
        elif name not in actual:
            problems.append(f'{name}: documented but not built')
        elif actual[name] != doc[name]:
            extra = actual[name] - doc[name]
            missing = doc[name] - actual[name]
            if extra:
                problems.append(f'{name}: links {" ".join(sorted(extra))}, which the layer diagram does not allow')
            if missing:
                problems.append(f'{name}: documented to depend on {" ".join(sorted(missing))}, but does not')
    for c in cycles(actual):
        problems.append('cycle: ' + ' -> '.join(c))
    if problems:
        print('\nlayering check FAILED:')
        for p in problems:
            print('  ' + p)
        return 1
    print('\nlayering check: the build matches docs/architecture.md')
    return 0


if __name__ == '__main__':
    sys.exit(main())
