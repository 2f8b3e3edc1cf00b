#!/usr/bin/env python3
"""test_layers.py -- the include graph of the C sources against the layer table of
docs/architecture.md (the same walls that core/CMakeLists.txt builds: each layer's
include path holds only the layers below it).

A file in layer L may include a project header only if that header lives in L or in a layer
that L may see.  Headers not found in the tree (system and library headers) are not checked,
except the Lua headers, which only lua/ may include.  The checker is first run on a small
synthetic tree with a deliberate upward include, so this test cannot pass by checking
nothing.
"""
import os
import re
import sys
import tempfile

# layer -> layers it may include from (besides itself).  Keep in step with
# core/CMakeLists.txt and docs/architecture.md.
ALLOWED = {
    "core":         set(),
    "core/fe":      {"core"},
    "core/io":      {"core", "core/fe"},
    "core/par":     {"core"},
    "core/modal":   {"core", "core/fe", "core/par"},
    "core/contact": {"core"},
    "core/mbs":     {"core"},
    "core/sim":     {"core", "core/fe", "core/io", "core/modal", "core/par", "core/contact",
                     "core/mbs"},
    "core/post":    {"core", "core/fe", "core/io", "core/modal"},
    "renderer":     {"core", "core/fe", "core/io", "core/modal", "core/par", "core/contact",
                     "core/mbs", "core/sim", "core/post"},
    "lua":          {"core", "core/fe", "core/io", "core/modal", "core/par", "core/contact",
                     "core/mbs", "core/sim", "core/post", "renderer"},
}
LUA_HEADERS = {"lua.h", "lauxlib.h", "lualib.h", "luaconf.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)


def scan(root):
    """Return ({header name: layer}, [(file, layer, [included names])])."""
    where, files = {}, []
    for layer in ALLOWED:
        d = os.path.join(root, layer)
        if not os.path.isdir(d):
            continue
        for f in sorted(os.listdir(d)):
            if f.endswith((".c", ".h")):
                path = os.path.join(d, f)
                if f.endswith(".h"):
                    if f in where:
                        raise SystemExit("header %s exists in %s and %s" % (f, where[f], layer))
                    where[f] = layer
                with open(path, encoding="utf-8", errors="replace") as fh:
                    files.append((os.path.join(layer, f), layer, INCLUDE.findall(fh.read())))
    return where, files


def violations(root):
    where, files = scan(root)
    bad = []
    for path, layer, incs in files:
        for h in incs:
            base = os.path.basename(h)
            if base in LUA_HEADERS and layer != "lua":
                bad.append("%s includes the Lua header %s (only lua/ may)" % (path, h))
                continue
            hl = where.get(base)
            if hl is None or hl == layer or hl in ALLOWED[layer]:
                continue
            bad.append("%s (layer %s) includes %s from layer %s; allowed: %s"
                       % (path, layer, h, hl, ", ".join(sorted(ALLOWED[layer])) or "none"))
    return bad, len(files)


def self_check():
    with tempfile.TemporaryDirectory() as t:
        for layer, name, text in [("core", "ctx.h", ""),
                                  ("core/fe", "model.h", '#include "ctx.h"\n'),
                                  ("core/mbs", "mbs.c", '#include "ctx.h"\n#include "model.h"\n'),
                                  ("core/contact", "x.c", "#include <lua.h>\n")]:
            os.makedirs(os.path.join(t, layer), exist_ok=True)
            with open(os.path.join(t, layer, name), "w") as fh:
                fh.write(text)
        bad, _ = violations(t)
        assert len(bad) == 2, bad
        assert "core/mbs/mbs.c" in bad[0] or "core/mbs/mbs.c" in bad[1], bad


def main():
    src = os.environ.get("BALLAST_SOURCE") or os.path.join(os.path.dirname(__file__), "..", "..")
    self_check()
    bad, n = violations(src)
    assert n > 60, "only %d source files found under %s" % (n, src)
    for b in bad:
        print("layer violation:", b)
    print("%d files checked, %d violations" % (n, len(bad)))
    if bad:
        print("0 passed, 1 failed")
        sys.exit(1)
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
