#!/usr/bin/env python3
"""The include rules of docs/ARCHITECTURE.md ("Invariants"), checked on every source file.

Each rule: files under FOLDER may not include any header matching one of the patterns, neither
directly nor through the project's own headers (a chip core that includes a header which
includes i2c-dev fails as if it had included i2c-dev itself). Besides: the folders of devices/
include each other without a cycle (bus <-> chips was one). test_check_includes.py proves that
every rule fails on a tree that breaks it."""
import argparse
import os
import re
import sys

DEFAULT_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
SOURCE_DIRS = ["devices", "estimator", "ipc", "daemon", "tools", "tests", "bench"]
EXTENSIONS = (".cpp", ".hpp", ".h", ".c")

BUS_HEADERS = [r"^linux/i2c", r"^linux/spi/", r"^hidapi", r"^gpiod", r"^libusb", r"^sys/ioctl\.h$"]
# A chip core sees the RegisterBus interface, its own folder and the small shared headers at the
# top of devices/ (units, format_number, byte order, device.hpp for DeviceError): nothing else of
# the project, so it cannot reach a transport, a backend or another folder's state.
CHIP_PROJECT = [r"^devices/(?!chips/|regbus/|[^/]+$)", r"^(ipc|daemon|estimator|tools)/"]
RULES = [
    # (folder, exempt folder or None, forbidden include patterns, why)
    ("estimator", None,
     [r"^devices/", r"^ipc/", r"^daemon/", r"^tools/", r"^sys/", r"^unistd\.h$", r"^thread$",
      r"^mutex$", r"^fstream$", r"^iostream$", r"^chrono$"],
     "the estimator is a pure library: no I/O, threads or clocks"),
    ("devices", None, [r"^ipc/", r"^daemon/", r"^estimator/", r"^tools/"],
     "devices/ knows nothing of the protocol, the daemon or the estimator"),
    ("ipc", None, [r"^devices/", r"^daemon/", r"^estimator/", r"^tools/"],
     "ipc/ knows nothing of devices, the daemon or the estimator"),
    ("tools", None, [r"^daemon/"], "imuctl talks to the daemon only through the socket"),
    ("devices/chips", None, BUS_HEADERS, "chip drivers talk to a RegisterBus, never to a bus directly"),
    ("devices/chips", None, CHIP_PROJECT,
     "chip drivers include only devices/regbus/, devices/chips/ and devices/*.hpp"),
    ("devices/regbus", None, [r"^devices/[^/]+/"] + BUS_HEADERS,
     "the RegisterBus interface stands alone: devices/*.hpp only"),
    ("devices/serial", None, [r"^linux/i2c", r"^linux/spi/", r"^hidapi", r"^gpiod", r"^libusb"],
     "the serial backend has no business with other buses"),
    ("", "devices/gpio", [r"^gpiod"], "all libgpiod code is in devices/gpio/"),
]
# Pure decoders: no fd, termios or thread (the serial device owns those).
PURE_DECODERS = ["vectornav", "witmotion", "mip", "text_lines", "checksums", "decoder",
                 "bno055_uart"]
DECODER_FORBIDDEN = [r"^termios\.h$", r"^unistd\.h$", r"^fcntl\.h$", r"^poll\.h$", r"^thread$",
                     r"^sys/"]


class Tree:
    """The source files under `root` and what each includes, directly and transitively."""

    def __init__(self, root):
        self.root = root
        self._direct = {}

    def sources(self, folder=""):
        top = os.path.join(self.root, folder) if folder else self.root
        dirs = [top] if folder else [os.path.join(self.root, d) for d in SOURCE_DIRS]
        for base in dirs:
            for d, subdirs, files in os.walk(base):
                subdirs[:] = sorted(s for s in subdirs if not s.startswith("build"))
                for f in sorted(files):
                    if f.endswith(EXTENSIONS):
                        yield os.path.relpath(os.path.join(d, f), self.root)

    def direct(self, rel):
        """[(include as written, project file it names or None)]."""
        if rel not in self._direct:
            with open(os.path.join(self.root, rel), encoding="utf-8", errors="replace") as f:
                names = INCLUDE.findall(f.read())
            self._direct[rel] = [(n, self._resolve(n, rel)) for n in names]
        return self._direct[rel]

    def _resolve(self, name, rel):
        for cand in (name, os.path.join(os.path.dirname(rel), name)):
            cand = os.path.normpath(cand)
            if os.path.isfile(os.path.join(self.root, cand)):
                return cand
        return None

    def closure(self, rel):
        """{include: [the project headers it came through]}, breadth first (shortest chain)."""
        seen = {}
        queue = [(rel, [])]
        visited = {rel}
        while queue:
            cur, chain = queue.pop(0)
            for name, target in self.direct(cur):
                seen.setdefault(name, chain)
                if target and target not in visited:
                    visited.add(target)
                    queue.append((target, chain + [target]))
        return seen


def in_folder(rel, folder):
    return not folder or rel == folder or rel.startswith(folder + "/")


def describe(rel, inc, chain, why):
    via = " (through %s)" % " -> ".join(chain) if chain else ""
    return "%s includes <%s>%s: %s" % (rel, inc, via, why)


def check_rules(tree):
    problems, checked = [], set()
    for folder, exempt, patterns, why in RULES:
        for rel in tree.sources(folder):
            if exempt and in_folder(rel, exempt):
                continue
            checked.add(rel)
            for inc, chain in tree.closure(rel).items():
                if any(re.search(p, inc) for p in patterns):
                    problems.append(describe(rel, inc, chain, why))
    for name in PURE_DECODERS:
        for ext in (".hpp", ".cpp"):
            rel = os.path.join("devices", "serial", name + ext)
            if not os.path.exists(os.path.join(tree.root, rel)):
                continue
            for inc, chain in tree.closure(rel).items():
                if any(re.search(p, inc) for p in DECODER_FORBIDDEN):
                    problems.append(describe(rel, inc, chain,
                                             "decoders are pure byte-stream functions"))
    return problems, len(checked)


def folder_of(rel):
    """The node of the devices/ folder graph: devices/<name>, or the top level; registry.cpp,
    the scheme table above every backend, is a node of its own."""
    parts = rel.split("/")
    if len(parts) > 2:
        return "devices/" + parts[1]
    return rel if parts[1] == "registry.cpp" else "devices/*.hpp"


def folder_graph(tree):
    """{folder: {folder it includes: an example 'file -> header'}} over devices/."""
    graph = {}
    for rel in tree.sources("devices"):
        a = folder_of(rel)
        graph.setdefault(a, {})
        for _, target in tree.direct(rel):
            if target and in_folder(target, "devices"):
                b = folder_of(target)
                if b != a:
                    graph[a].setdefault(b, "%s -> %s" % (rel, target))
    return graph


def find_cycles(graph):
    """One cycle per strongly connected component of more than one folder (Tarjan)."""
    index, low, stack, on, comps = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(set(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    cycles = []
    for comp in comps:
        start = min(comp)
        path, parent = None, {start: None}
        queue = [start]
        while queue and path is None:  # the shortest way back to start inside the component
            v = queue.pop(0)
            for w in sorted(graph[v]):
                if w == start:
                    path = [start]
                    while v != start:
                        path.insert(1, v)
                        v = parent[v]
                    path.append(start)
                    break
                if w in comp and w not in parent:
                    parent[w] = v
                    queue.append(w)
        cycles.append(path)
    return cycles


def check_cycles(tree):
    graph = folder_graph(tree)
    problems = []
    for cycle in find_cycles(graph):
        edges = ["%s (%s)" % (b, graph[a][b]) for a, b in zip(cycle, cycle[1:])]
        problems.append("folder cycle: %s -> %s" % (cycle[0], " -> ".join(edges)))
    return problems


def check(root):
    """(problems, files checked)."""
    tree = Tree(root)
    problems, checked = check_rules(tree)
    return problems + check_cycles(tree), checked


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=DEFAULT_ROOT)
    ap.add_argument("--min-files", type=int, default=50)
    args = ap.parse_args()
    problems, checked = check(args.root)
    if checked < args.min_files:
        problems.append("only %d files checked: is the tree where this script expects it?" % checked)
    for p in problems:
        print("FAIL", p)
    print("%d files checked, %d problems" % (checked, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
