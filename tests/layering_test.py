#!/usr/bin/python3
"""The layer order of the source tree, checked on every #include.

    SDK  include/fathom (math, marine, ABI)
      <  sim
      <  plugins, controllers   (siblings: neither includes the other)
    sim
      <  render, sysid
      <  sweep                  (above render)
      <  app
    fuzz (the libFuzzer targets): the SDK, sim, sysid and sweep
    examples (out-of-tree plugins): the SDK only

A file may include its own layer and the layers below it, nothing else:
plugins and controllers see only the SDK and their own folder, sim never sees
render, sysid or app, the SDK sees only itself. An include is classified by the
file it resolves to, the way the compiler finds it: a quoted include next to
the including file first, then from the layer roots ("sim/bus.h") and the SDK
root (include/: "fathom/..."). Also refused: a relative include ("../x.h")
that leaves the including file's layer (write it from the layer root, where
the build decides whether it is visible), an include of tests/ or bench/ from
a layer, a quoted include that resolves to no file, and a C/C++ file outside
every layer (add its folder to LAYERS).

Scanned: every C/C++ source and header of the tree but tests/, bench/, build*/
and hidden folders. Violations are printed as "file:line: rule: message"; the
exit code is 1 when there are any.

    layering_test.py [--root DIR]   check a tree (default: this repository)
    layering_test.py --self-check   plant violations in a temporary tree and
                                    check that each is reported, and that a
                                    clean tree passes
"""

import os
import re
import sys
import tempfile

# Layer -> the layers its files may include (itself included).
LAYERS = {
    "sdk": {"sdk"},
    "sim": {"sdk", "sim"},
    "plugins": {"sdk", "plugins"},
    "controllers": {"sdk", "controllers"},
    "render": {"sdk", "sim", "render"},
    "sysid": {"sdk", "sim", "sysid"},
    "sweep": {"sdk", "sim", "render", "sweep"},
    "app": {"sdk", "sim", "render", "sysid", "sweep", "app"},
    "examples": {"sdk"},
    "python": {"sdk", "sim", "python"},
    "fuzz": {"sdk", "sim", "sysid", "sweep", "fuzz"},
}
# Top-level folders that are layers (the SDK is include/).
FOLDER_LAYER = {"include": "sdk", "sim": "sim", "plugins": "plugins", "controllers": "controllers",
                "render": "render", "sysid": "sysid", "sweep": "sweep", "app": "app", "examples": "examples",
                "python": "python", "fuzz": "fuzz"}
NOT_SCANNED = {"tests", "bench"}
SOURCE_EXT = (".h", ".hh", ".hpp", ".hxx", ".inl", ".ipp", ".c", ".cc", ".cpp", ".cxx")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of(rel):
    """The layer of a path relative to the root, or None (outside every layer)."""
    top = rel.split("/", 1)[0]
    if top == "include":
        return "sdk" if rel.startswith("include/fathom/") else None
    return FOLDER_LAYER.get(top)


def strip_comments(text):
    """The text with comments blanked out, line structure kept."""
    out, i, n = [], 0, len(text)
    in_block = False
    while i < n:
        if in_block:
            j = text.find("*/", i)
            if j < 0:
                out.append(re.sub(r"[^\n]", " ", text[i:]))
                break
            out.append(re.sub(r"[^\n]", " ", text[i:j + 2]))
            i, in_block = j + 2, False
            continue
        c = text[i]
        if c == '"':  # a string literal: copied as is
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            in_block = True
        else:
            out.append(c)
            i += 1
    return "".join(out)


def source_files(root):
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root).replace(os.sep, "/")
        if rel_dir == ".":
            dirnames[:] = [d for d in dirnames if not (d.startswith(".") or d.startswith("build") or d in NOT_SCANNED)]
        else:
            dirnames[:] = [d for d in dirnames if not d.startswith(".")]
        dirnames.sort()
        for f in sorted(filenames):
            if f.endswith(SOURCE_EXT):
                yield os.path.join(dirpath, f)


def resolve(root, path, quote, target):
    """The file an include names, relative to root (None: not in the tree), and
    whether it was found next to the including file."""
    here = os.path.dirname(path)
    if quote:
        local = os.path.normpath(os.path.join(here, target))
        if os.path.isfile(local):
            return os.path.relpath(local, root).replace(os.sep, "/"), True
    for base in (root, os.path.join(root, "include")):
        cand = os.path.normpath(os.path.join(base, target))
        if os.path.isfile(cand) and not os.path.relpath(cand, root).startswith(".."):
            return os.path.relpath(cand, root).replace(os.sep, "/"), False
    return None, False


def check(root):
    """All violations of the tree at root: (file, line, rule, message)."""
    root = os.path.abspath(root)
    found = []
    for path in source_files(root):
        rel = os.path.relpath(path, root).replace(os.sep, "/")
        layer = layer_of(rel)
        if layer is None:
            found.append((rel, 1, "outside-layers",
                          "a C/C++ file outside every layer (include/fathom, sim, plugins, controllers, render, "
                          "sysid, app, examples): move it, or add its folder to LAYERS in tests/layering_test.py"))
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            text = strip_comments(f.read())
        for lineno, line in enumerate(text.split("\n"), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            quote, target = m.group(1) == '"', m.group(2).strip()
            spelled = ('"%s"' if quote else "<%s>") % target
            angle_layer = target.split("/", 1)[0] in FOLDER_LAYER or target.startswith("fathom/")
            if not quote and not angle_layer:
                continue  # a system or third-party header
            to, local = resolve(root, path, quote, target)
            if to is None:
                if quote or target.startswith("fathom/"):
                    found.append((rel, lineno, "unresolved", "#include %s names no file of the tree" % spelled))
                continue
            to_layer = layer_of(to)
            if ".." in target.split("/") and to_layer != layer:
                found.append((rel, lineno, "relative-leaves-layer",
                              "#include %s reaches out of the %s layer with '..' into %s: write the path from the "
                              "layer root (e.g. \"%s\"), where the build decides whether it is visible"
                              % (spelled, layer, to, to[len("include/"):] if to.startswith("include/") else to)))
                continue
            if to_layer is None:
                found.append((rel, lineno, "not-a-layer",
                              "#include %s is %s, which is not part of any layer (tests and benchmarks are not "
                              "included by the tree)" % (spelled, to)))
                continue
            if to_layer not in LAYERS[layer]:
                allowed = ", ".join(sorted(LAYERS[layer]))
                found.append((rel, lineno, "layer-order",
                              "#include %s: the %s layer may not include %s (%s); it may include: %s"
                              % (spelled, layer, to_layer, to, allowed)))
    return found


def report(found):
    for rel, line, rule, message in found:
        print("%s:%d: %s: %s" % (rel, line, rule, message))


def self_check():
    """Plant one violation of each rule in a small tree next to clean files."""
    files = {
        # Clean: each layer including what it may.
        "include/fathom/a.h": '#include <vector>\n#include <fathom/b.h>\n',
        "include/fathom/b.h": '// #include "sim/s.h" in a comment is no include\n',
        "sim/s.h": '#include <fathom/a.h>\n',
        "sim/s.cc": '#include "sim/s.h"\n#include "s.h"\n/* #include "render/r.h"\n */\n',
        "plugins/p/p.cc": '#include <fathom/a.h>\n#include "p_model.h"\n#include "plugins/common/c.h"\n',
        "plugins/p/p_model.h": '',
        "plugins/common/c.h": '',
        "controllers/c/c.cc": '#include "controllers/common/k.h"\n#include "../common/k.h"\n',
        "controllers/common/k.h": '#include <Eigen/Dense>\n',
        "render/r.h": '#include "sim/s.h"\n',
        "sysid/y.h": '#include "sim/s.h"\n',
        "app/m.cc": '#include "render/r.h"\n#include "sysid/y.h"\n#include <fathom/a.h>\n',
        "examples/e/e.cc": '#include <fathom/a.h>\n',
        "tests/t.cc": '#include "plugins/p/p_model.h"\n#include "app/m.cc"\n',  # not scanned
        "bench/b.cc": '#include "controllers/common/k.h"\n',                    # not scanned
        "build-x/gen.h": '#include "app/m.cc"\n',                                 # not scanned
    }
    planted = {
        ("plugins/p/bad.cc", 2, "layer-order"): '#include <fathom/a.h>\n#include "sim/s.h"\n',
        ("plugins/p/sibling.cc", 1, "layer-order"): '#include "controllers/common/k.h"\n',
        ("controllers/c/reach.cc", 1, "relative-leaves-layer"): '#include "../../plugins/p/p_model.h"\n',
        ("sim/up.cc", 3, "layer-order"): '#include "sim/s.h"\n\n#include "render/r.h"\n',
        ("include/fathom/low.h", 1, "layer-order"): '#include "sim/s.h"\n',
        ("render/side.cc", 1, "layer-order"): '#include "sysid/y.h"\n',
        ("sysid/app.cc", 1, "layer-order"): '#include <app/m.cc>\n',
        ("examples/e/x.cc", 1, "layer-order"): '#include "plugins/common/c.h"\n',
        ("app/t.cc", 1, "not-a-layer"): '#include "tests/t.cc"\n',
        ("app/missing.cc", 1, "unresolved"): '#include "sim/nope.h"\n',
        ("sim/rel.cc", 1, "relative-leaves-layer"): '#include "../render/r.h"\n',
        ("stray/x.cc", 1, "outside-layers"): '',
    }
    failures = []
    with tempfile.TemporaryDirectory(prefix="fathom_layering_") as root:
        def write(rel, text):
            p = os.path.join(root, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w") as f:
                f.write(text)
        for rel, text in files.items():
            write(rel, text)
        clean = check(root)
        if clean:
            failures.append("the clean tree should pass, got:")
            failures += ["  %s:%d: %s: %s" % v for v in clean]
        for (rel, _line, _rule), text in planted.items():
            write(rel, text)
        got = {(rel, line, rule) for rel, line, rule, _ in check(root)}
        for want in planted:
            if want not in got:
                failures.append("planted violation not reported: %s:%d (%s)" % want)
        for extra in sorted(got - set(planted)):
            failures.append("reported but not planted: %s:%d (%s)" % extra)
    if failures:
        print("layering self-check FAILED:")
        print("\n".join(failures))
        return 1
    print("layering self-check: a clean tree passes; all %d planted violations are reported" % len(planted))
    return 0


def main(argv):
    if "--self-check" in argv:
        return self_check()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    if "--root" in argv:
        root = argv[argv.index("--root") + 1]
    found = check(root)
    report(found)
    if found:
        print("%d layering violation(s); the layer order is in tests/layering_test.py" % len(found))
        return 1
    print("layering: every #include of %s keeps the layer order" % os.path.abspath(root))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
