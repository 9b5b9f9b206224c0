#!/usr/bin/env python3
"""The layering test: every #include in lib/ stays within what its area links.

The allowed dependencies are the CMake targets' link lists, which
lib/CMakeLists.txt writes to <build>/nncd_layers.txt as "<area>: <areas>"
(docs/DESIGN.md, "Areas and layers"). An area's folder (lib/include/nncd/<f>/
and lib/src/<f>/) may include headers of its own folder and of every area it
links, directly or through another area. Targets nn_cgal and nn_factory
share the nn folder. The test also checks that lib/src/ has no file outside
an area folder, and, on a made-up tree, that an upward include is caught.

  test_layers.py --layers build/nncd_layers.txt [--root .]
"""
import argparse
import re
import sys
import tempfile
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s*"nncd/([a-z_]+)/([^"]+)"', re.M)


def read_layers(path):
    """{target area: set of linked target areas} from nncd_layers.txt."""
    layers = {}
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        if not line.strip():
            continue
        name, sep, deps = line.partition(":")
        if not sep or not re.fullmatch(r"[a-z_]+", name.strip()):
            raise SystemExit(f"{path}:{number}: expected '<area>: <areas>', got {line!r}")
        layers[name.strip()] = set(deps.split())
    return layers


def folder_of(target, folders):
    """The source folder of a target area: itself, or its prefix (nn_cgal -> nn)."""
    if target in folders:
        return target
    prefix = target.split("_")[0]
    return prefix if prefix in folders else None


def allowed_folders(layers, folders):
    """{folder: folders it may include}: the closure of its targets' links."""
    closure = {}

    def reach(target, seen):
        for dep in layers.get(target, ()):
            if dep not in seen:
                seen.add(dep)
                reach(dep, seen)
        return seen

    for target in layers:
        folder = folder_of(target, folders)
        if folder is None:
            continue
        mine = closure.setdefault(folder, {folder})
        mine.update(f for f in (folder_of(t, folders) for t in reach(target, set())) if f)
    return closure


def violations(root, layers):
    """Every include of lib/ that its area may not make, and every stray file."""
    root = Path(root)
    include_root, src_root = root / "lib/include/nncd", root / "lib/src"
    folders = {p.name for p in include_root.iterdir() if p.is_dir()}
    allowed = allowed_folders(layers, folders)
    found = []
    for folder in sorted(folders):
        if folder not in allowed:
            found.append(f"lib/include/nncd/{folder}/: no CMake target of that area in the layers file")
    for stray in sorted(p for p in src_root.iterdir() if p.is_file()):
        found.append(f"{stray.relative_to(root)}: outside an area folder (lib/src/<area>/)")
    for base in (include_root, src_root):
        for folder_path in sorted(p for p in base.iterdir() if p.is_dir()):
            folder = folder_path.name
            if folder not in folders:
                found.append(f"{folder_path.relative_to(root)}/: not an area (no lib/include/nncd/{folder}/)")
                continue
            for path in sorted(folder_path.rglob("*")):
                if path.suffix not in (".hpp", ".cpp", ".h"):
                    continue
                text = path.read_text()
                for match in INCLUDE.finditer(text):
                    used = match.group(1)
                    if used not in allowed.get(folder, {folder}):
                        line = text.count("\n", 0, match.start()) + 1
                        found.append(f"{path.relative_to(root)}:{line}: area {folder} includes "
                                     f"nncd/{used}/{match.group(2)}, but {folder} does not link {used} "
                                     f"(it may use: {', '.join(sorted(allowed[folder] - {folder})) or 'nothing'})")
    return found


def self_test():
    """The check fails where it should: an upward include and a stray file."""
    layers = {"core": set(), "space": {"core"}, "nn": {"space"}, "collision": {"space"}}
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for folder in layers:
            (root / "lib/include/nncd" / folder).mkdir(parents=True)
            (root / "lib/src" / folder).mkdir(parents=True)
        (root / "lib/include/nncd/nn/index.hpp").write_text('#include "nncd/space/space.hpp"\n'
                                                            '#include "nncd/core/rng.hpp"\n')
        (root / "lib/src/space/spec.cpp").write_text('#include "nncd/space/spec.hpp"\n')
        assert violations(root, layers) == [], violations(root, layers)
        (root / "lib/src/space/spec.cpp").write_text('#include "nncd/space/spec.hpp"\n  #include "nncd/nn/index.hpp"\n')
        (root / "lib/include/nncd/collision/checker.hpp").write_text('#include "nncd/nn/index.hpp"\n')
        (root / "lib/src/flat.cpp").write_text("\n")
        found = violations(root, layers)
        expected = ["lib/src/flat.cpp: outside", "lib/include/nncd/collision/checker.hpp:1: area collision includes",
                    "lib/src/space/spec.cpp:2: area space includes nncd/nn/index.hpp"]
        for want in expected:
            assert any(f.startswith(want) for f in found), (want, found)
        assert len(found) == len(expected), found
    print("self-test: an upward include and a stray source file are reported")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--layers", required=True, help="nncd_layers.txt written by lib/CMakeLists.txt")
    parser.add_argument("--root", default=Path(__file__).resolve().parents[1], help="the source tree")
    args = parser.parse_args()
    self_test()
    layers = read_layers(args.layers)
    found = violations(args.root, layers)
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} layering violation(s)")
        return 1
    print(f"{len(layers)} targets; every include of lib/ is within what its area links")
    return 0


if __name__ == "__main__":
    sys.exit(main())
