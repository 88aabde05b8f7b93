#!/usr/bin/env python3
"""clang-tidy over every C++ source of firmware/, hal/ and sim_host/ (the project's .clang-tidy;
sim_host/.clang-tidy inherits it with the exclusions host code needs; warnings are errors), in
parallel, with a result cache.

A clean result is cached under ~/.cache/dp-clang-tidy (outside the tree, like the HIL kernel),
keyed by the clang-tidy version, the .clang-tidy files that apply to it, the file's compile
command and the contents of every file it includes (from the compiler's .d dependency file). A change to any of them re-runs
the file; findings are never cached. Eigen-heavy files cost 10-15 s each, which is why.

Usage: run_clang_tidy.py SOURCE_DIR BUILD_DIR   (standard library only)
"""
import concurrent.futures
import hashlib
import json
import os
import re
import subprocess
import sys


def ninja_deps(build):
    """{object file: [included files]} from Ninja's dependency log (the compiler's .d files are
    folded into it and deleted). Entries not marked VALID (stale object) are left out."""
    proc = subprocess.run(["ninja", "-C", build, "-t", "deps"], capture_output=True, text=True)
    deps, current = {}, None
    for line in proc.stdout.splitlines():
        if not line.strip():
            current = None
        elif not line.startswith(" "):
            obj, _, info = line.partition(": #deps")
            current = obj if "(VALID)" in info else None
            if current:
                deps[current] = []
        elif current:
            deps[current].append(line.strip())
    return deps


def cache_key(entry, src, build, tidy_version, config, all_deps):
    # Paths are keyed relative to the source and build trees, so a clone elsewhere (CI) reuses
    # the results of a clean run of the same content.
    def rel(text):
        return text.replace(build, "<BUILD>").replace(src, "<SRC>")

    h = hashlib.sha256()
    h.update(tidy_version.encode())
    h.update(config)
    h.update(rel(json.dumps(entry, sort_keys=True)).encode())
    output = entry.get("output")
    if not output:  # CMake 3.25 leaves it out: take it from "-o <file>" in the command
        m = re.search(r"\s-o\s+(\S+)", entry.get("command", ""))
        if not m:
            return None
        output = m.group(1)
    deps = all_deps.get(output)
    if deps is None:
        return None
    for d in sorted(set(deps)):
        path = d if os.path.isabs(d) else os.path.join(entry.get("directory", build), d)
        try:
            with open(path, "rb") as f:
                h.update(rel(path).encode())
                h.update(hashlib.sha256(f.read()).digest())
        except OSError:
            return None
    # The source itself (also in deps, but be explicit).
    with open(entry["file"], "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def main():
    src, build = (os.path.abspath(a) for a in sys.argv[1:3])
    db = json.load(open(os.path.join(build, "compile_commands.json")))
    pattern = re.compile("^" + re.escape(src) + "/(firmware|hal|sim_host)/.*\\.cpp$")
    entries = {e["file"]: e for e in db if pattern.match(e["file"])}
    if not entries:
        print("clang-tidy: no firmware/, hal/ or sim_host/ sources in", build, file=sys.stderr)
        return 2
    tidy_version = subprocess.run(["clang-tidy", "--version"], capture_output=True, text=True).stdout
    root_config = open(os.path.join(src, ".clang-tidy"), "rb").read()

    def config_of(path):
        """The bytes of every .clang-tidy from the file's folder up to the source root."""
        out, d = b"", os.path.dirname(path)
        while d.startswith(src):
            c = os.path.join(d, ".clang-tidy")
            if os.path.exists(c) and d != src:
                out += open(c, "rb").read()
            if d == src:
                break
            d = os.path.dirname(d)
        return root_config + out
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "dp-clang-tidy")
    os.makedirs(cache, exist_ok=True)

    all_deps = ninja_deps(build)

    def run(entry):
        key = cache_key(entry, src, build, tidy_version, config_of(entry["file"]), all_deps)
        if key and os.path.exists(os.path.join(cache, key)):
            return entry["file"], True, "", True
        proc = subprocess.run(["clang-tidy", "--quiet", "-p", build, entry["file"]],
                              capture_output=True, text=True, cwd=src)
        out = proc.stdout + proc.stderr
        lines = [l for l in out.splitlines()
                 if not re.match(r"^\d+ warnings?( and \d+ errors?)? generated\.$", l)]
        clean = proc.returncode == 0 and not any(re.search(r"(warning|error):", l) for l in lines)
        if clean and key:
            open(os.path.join(cache, key), "w").close()
        return entry["file"], clean, "\n".join(lines), False

    failed = 0
    cached = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for path, clean, text, was_cached in pool.map(run, sorted(entries.values(), key=lambda e: e["file"])):
            cached += was_cached
            if not clean:
                failed += 1
                print(text)
    print(f"clang-tidy: {len(entries)} files ({cached} unchanged since a clean run), "
          f"{'clean' if failed == 0 else f'{failed} with FINDINGS'}")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
