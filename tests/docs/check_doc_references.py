#!/usr/bin/env python3
"""Checks that what README.md and docs/*.md cite still exists in the tree.

  (a) paths: a repository path in backticks, in a code block or a Markdown link must name a
      tracked file or folder (globs, {a,b} and <placeholder> allowed);
  (b) options: a `--option` given to one of the project's programs (`prog --opt` in one span
      or command line, or a span `--opt` after `prog` was named in the same sentence) must be
      listed by `prog --help` (built programs) or appear in the program's source (scripts);
      what a script hands on (after `--`, `--console-arg X`) is checked against its receiver;
  (c) tests: a ctest name cited (`Suite.Case`, `Suite.*`, `sil.name`, `fuzz_smoke_*`) must
      match a test of `ctest -N` (or a case of a gtest program that one of them runs whole);
  (d) keys: a TOML key cited as `[table].key` must be a key some program reads (a string
      literal in its sources) or one a tracked .toml file sets.

A reference that is meant not to resolve goes in the allow-list (one per line, with a reason).
An allow-list entry that no longer matches anything is an error too, so the list stays short.

Usage: check_doc_references.py --root REPO --bin BUILD/bin --build BUILD [--ctest CTEST]
                               [--allow FILE] [DOC.md ...]
       check_doc_references.py --self-test --root REPO --bin BUILD/bin --build BUILD
"""
import argparse
import fnmatch
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

# Programs of other projects: naming one ends the attribution of the options that follow.
EXTERNAL = {
    "cmake", "ctest", "ninja", "make", "git", "python3", "python", "pip", "candump", "cansend",
    "lcm-logplayer", "lcm-gen", "lcm-spy", "perf", "llvm-cov", "llvm-profdata", "coverage",
    "ip", "sudo", "qemu-system-x86_64", "modprobe", "insmod", "idlc", "openssl", "strace",
    "chromium", "apt-get", "cd", "env", "bash", "sh", "nice", "timeout", "kill", "sleep",
    "echo", "cat", "ls", "duplicates", "gdb", "valgrind", "dask", "ssh", "export",
}
# Scripts that hand the options they do not take themselves to another program.
FORWARDS = {"run_demo.sh": "sim", "sil_run.sh": "sim"}
# Options whose value is an option of another program (sil_run.sh --console-arg --record).
ARG_PASS = {"--console-arg": "ground-console", "--fsw-arg": "fsw", "--sim-arg": "sim"}
# Endings of tracked sources: a bare name or a relative path with one of these must exist
# (run outputs such as summary.json or a campaign's scenario.toml are not checked).
SOURCE_EXT = (".cpp", ".hpp", ".h", ".py", ".sh", ".lcm", ".dbc", ".idl", ".cmake")
PATH_EXT = SOURCE_EXT + (".toml", ".md", ".xml", ".txt", ".json")
# Endings that make a dotted word a file name, not a test name.
FILE_EXT = PATH_EXT + (".c", ".csv", ".html", ".lcmlog", ".log", ".state", ".so", ".o", ".a",
                       ".gz", ".pem", ".p7s", ".crl", ".svg", ".png", ".tar")
SENTENCE_END = re.compile(r"[.!?:]\s+([A-Z(*]|$)|\|")
OPTION = re.compile(r"^--[A-Za-z][A-Za-z0-9_-]*")
GTEST_NAME = re.compile(r"^([a-z][a-z0-9_]*\.)?[A-Z][A-Za-z0-9_]*\.[A-Za-z0-9_*]+$")
DOTTED_NAME = re.compile(r"^[a-z][a-z0-9_]*(\.[a-z0-9_*]+)+$")
UNDERSCORE_NAME = re.compile(r"^[a-z][a-z0-9]*_[a-z0-9_*]+$")


class Tree:
    """What a reference may resolve to: tracked files, built programs, ctest names."""

    def __init__(self, root, bin_dir, build_dir, ctest):
        self.root = root
        self.bin_dir = bin_dir
        self.files, self.scripts = set(), {}
        for path, executable in tracked_files(root):
            self.files.add(path)
            if executable or path.endswith((".sh", ".py")):
                self.scripts.setdefault(os.path.basename(path), path)
        self.keys = set()      # TOML keys: quoted in the programs' sources, set in their files
        for f in self.files:
            if f.startswith("tests/"):
                continue                       # the tests quote misspelt keys on purpose
            if f.endswith((".cpp", ".hpp", ".py")):
                code = re.sub(r"(//|#).*", "", read(os.path.join(root, f)))   # not comments
                self.keys.update(re.findall(r'"([a-z_][a-z0-9_]*)"', code))
            elif f.endswith(".toml"):
                self.keys.update(re.findall(r"^\s*#?\s*([a-z_][a-z0-9_]*)\s*=",
                                            read(os.path.join(root, f)), re.M))
        self.dirs = {os.path.dirname(f) for f in self.files}
        for d in list(self.dirs):
            while d:
                d = os.path.dirname(d)
                self.dirs.add(d)
        self.top = {p.split("/", 1)[0] for p in self.files if "/" in p}
        self.binaries = set()
        if os.path.isdir(bin_dir):
            self.binaries = {f for f in os.listdir(bin_dir)
                             if os.access(os.path.join(bin_dir, f), os.X_OK)
                             and os.path.isfile(os.path.join(bin_dir, f))}
        out = subprocess.run([ctest, "--test-dir", build_dir, "--show-only=json-v1"], check=True,
                             capture_output=True, text=True).stdout
        listed = json.loads(out)["tests"]
        self.tests = [t["name"] for t in listed]
        # gtest programs that a ctest test runs whole (no --gtest_filter): their cases count.
        self.whole_programs = sorted({a for t in listed for a in t.get("command", [])
                                      if os.path.basename(a).startswith("test_")
                                      and os.path.dirname(a) == os.path.abspath(bin_dir)
                                      and not any("--gtest_filter" in x for x in t["command"])})
        if not self.tests:
            raise SystemExit(f"check_doc_references: no tests listed by ctest in {build_dir}")
        self.dotted_prefixes = {t.split(".")[0] for t in self.tests if DOTTED_NAME.match(t)}
        self.underscore_prefixes = {"_".join(t.split("_")[:2]) for t in self.tests
                                    if "." not in t and "_" in t}
        self._help = {}

    # -- paths ---------------------------------------------------------------------------
    def path_exists(self, pattern, strict):
        """strict: from the repository root; else a suffix of some tracked path (a path the
        doc gives relative to a folder it named, e.g. `formation_keeping/control_law.cpp`)."""
        pattern = pattern.rstrip("/")
        for p in expand_braces(re.sub(r"<[^>]*>", "*", pattern)):
            for cand in self.files | self.dirs:
                if strict and fnmatch.fnmatchcase(cand, p):
                    return True
                if not strict and (fnmatch.fnmatchcase(cand, p) or
                                   fnmatch.fnmatchcase(cand, "*/" + p)):
                    return True
        return False

    # -- programs ------------------------------------------------------------------------
    def program(self, word):
        """The program a command word names, or None. A script is named by its path or by a
        distinctive file name (`sil_run.sh`, `make-credentials`; not `.ci/run` as `run`)."""
        name = os.path.basename(word)
        if name in self.binaries:
            return name
        if name in self.scripts and ("/" in word or re.search(r"[._-]", name)):
            return name
        return None

    def help_text(self, prog):
        if prog not in self._help:
            if prog in self.binaries:
                try:
                    r = subprocess.run([os.path.join(self.bin_dir, prog), "--help"],
                                       capture_output=True, text=True, timeout=20,
                                       stdin=subprocess.DEVNULL)
                    text = r.stdout + r.stderr
                except subprocess.TimeoutExpired:
                    text = ""
                # A script copied into bin/ (ground-report) is also checked against its source.
                src = self.scripts.get(prog)
                if src:
                    text += read(os.path.join(self.root, src))
            else:
                text = read(os.path.join(self.root, self.scripts[prog]))
            self._help[prog] = text
        return self._help[prog]

    def has_option(self, prog, opt):
        pat = re.compile(r"(?<![\w-])" + re.escape(opt) + r"(?![\w-])")
        if pat.search(self.help_text(prog)):
            return True
        fwd = FORWARDS.get(prog)
        return bool(fwd and self.program(fwd) and pat.search(self.help_text(fwd)))

    # -- tests ---------------------------------------------------------------------------
    def is_test_citation(self, word):
        if word.lower().endswith(FILE_EXT):
            return False
        if GTEST_NAME.match(word):
            return True
        if DOTTED_NAME.match(word):
            return word.split(".")[0] in self.dotted_prefixes
        if UNDERSCORE_NAME.match(word):
            return "_".join(word.split("_")[:2]) in self.underscore_prefixes
        return False

    def test_exists(self, pattern):
        if any(fnmatch.fnmatchcase(t, pattern) or
               fnmatch.fnmatchcase(re.sub(r"/\d+$", "", t.split("/", 1)[-1]), pattern)
               for t in self.tests):
            return True
        return any(fnmatch.fnmatchcase(t, pattern) for t in self.whole_gtest_cases())

    def whole_gtest_cases(self):
        """Cases of the gtest programs that ctest runs whole (ground.dds_link runs
        test_ground_dds_link in a network namespace): `DdsLink.X` names one of those."""
        if not hasattr(self, "_whole"):
            self._whole = []
            for b in self.whole_programs:
                try:
                    out = subprocess.run([b, "--gtest_list_tests"],
                                         capture_output=True, text=True, timeout=20,
                                         stdin=subprocess.DEVNULL).stdout
                except subprocess.TimeoutExpired:
                    continue
                suite = ""
                for line in out.splitlines():
                    if line and not line.startswith(" "):
                        suite = line.split()[0]
                    elif line.strip() and suite:
                        self._whole.append(suite + line.split()[0])
        return self._whole


def tracked_files(root):
    """(path, executable) of every file of the tree: git's list in a checkout (so that a build
    folder or a stray file does not count), else every file outside build/ (a source tarball)."""
    r = subprocess.run(["git", "-C", root, "ls-files", "-s"], capture_output=True, text=True)
    if r.returncode == 0 and r.stdout:
        for line in r.stdout.splitlines():
            meta, path = line.split("\t", 1)
            if os.path.exists(os.path.join(root, path)):   # not deleted in the work tree
                yield path, meta.startswith("100755")
        return
    for d, subdirs, files in os.walk(root):
        subdirs[:] = [s for s in subdirs if s not in (".git", "build")]
        for f in files:
            full = os.path.join(d, f)
            yield os.path.relpath(full, root), os.access(full, os.X_OK)


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def expand_braces(s):
    m = re.search(r"\{([^{}]*,[^{}]*)\}", s)
    if not m:
        return [s]
    return [x for alt in m.group(1).split(",")
            for x in expand_braces(s[:m.start()] + alt + s[m.end():])]


def blocks(text):
    """(line number, kind, text) of each context: 'code' lines of fenced blocks (continuation
    lines joined), 'prose' blocks (a paragraph, a table, a list item)."""
    lines = text.split("\n")
    i, out, para, para_start = 0, [], [], 0

    def flush():
        if para:
            out.append((para_start, "prose", "\n".join(para)))
            para.clear()

    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("```"):
            flush()
            i += 1
            while i < len(lines) and not lines[i].lstrip().startswith("```"):
                start, cmd = i + 1, lines[i]
                while cmd.endswith("\\") and i + 1 < len(lines):
                    i += 1
                    cmd = cmd[:-1] + " " + lines[i]
                out.append((start, "code", cmd))
                i += 1
            i += 1
            continue
        if not line.strip() or re.match(r"\s*([-*]|\d+\.)\s", line) or line.startswith("#"):
            flush()
        if line.strip():
            if not para:
                para_start = i + 1
            para.append(line)
        i += 1
    flush()
    return out


def code_words(cmd):
    """Words of a shell command line, comment removed, split at pipes and command lists."""
    cmd = re.sub(r"(^|\s)#.*$", "", cmd)
    segments = re.split(r"\|\||&&|[|;()]", cmd)
    result = []
    for seg in segments:
        try:
            words = shlex.split(seg)
        except ValueError:
            words = seg.split()
        while words and re.match(r"^[A-Z_][A-Z0-9_]*=", words[0]):
            words = words[1:]                  # environment assignments
        if words:
            result.append(words)
    return result


def clean(word):
    word = word.strip("\"'")
    return re.sub(r"[,;:.)\]]+$", "", word) if not word.endswith(("...", "…")) else word


class Checker:
    def __init__(self, tree):
        self.tree = tree
        self.problems = []                     # (doc, line, kind, reference, message)

    def problem(self, doc, line, kind, ref, msg):
        self.problems.append((doc, line, kind, ref, msg))

    def check_doc(self, doc):
        text = read(os.path.join(self.tree.root, doc))
        doc_dir = os.path.dirname(doc)
        for line, kind, body in blocks(text):
            if kind == "code":
                self.check_command(doc, line, code_words(body), None)
                continue
            # Markdown links to files of the tree.
            for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", body):
                if re.match(r"^[a-z]+:", target):
                    continue
                path = os.path.normpath(os.path.join(doc_dir, target))
                if not self.tree.path_exists(path, strict=True):
                    self.problem(doc, line, "path", target, "link target does not exist")
            context, last = None, 0
            for m in re.finditer(r"`([^`\n]+)`", body):
                if SENTENCE_END.search(body[last:m.start()]):
                    context = None              # an option is the program's of its sentence
                last = m.end()
                at = line + body[:m.start()].count("\n")
                context = self.check_span(doc, at, m.group(1), context)

    def check_span(self, doc, line, span, context):
        cmds = code_words(span)
        words = span.split()
        if len(words) == 1:
            self.check_single_word(doc, line, clean(words[0]))
        if not cmds:
            return context
        first = cmds[0][0]
        if OPTION.match(first):
            cmds[0] = ([context] if context else ["--"]) + cmds[0]
        return self.check_command(doc, line, cmds, context)

    def check_single_word(self, doc, line, word):
        t = self.tree
        m = re.match(r"^\[\[?([a-z_.]+|follower\.<K>)\]\]?\.([a-z_][a-z0-9_]*)$", word)
        if m:
            if m.group(2) not in t.keys:
                self.problem(doc, line, "key", word, "no program reads this key")
            return
        w = word.replace("…", "*")
        w = re.sub(r"\.\.\.$", "*", w)
        if t.is_test_citation(w):
            if not t.test_exists(w):
                self.problem(doc, line, "test", word, "no ctest test matches")
            return
        if (w.startswith(("build/", "/", "~", "$", "<", ".")) or "://" in w or "=" in w
                or w.split("/", 1)[0] in t.top or w.startswith("-") or "::" in w
                or re.search(r"(^|/)[A-Z][A-Z0-9_]+(/|$)", w)
                or not re.match(r"^[\w./*{},<>-]+$", w)):
            return      # outputs, placeholders (DIR/), URLs, options, code; top: strict below
        if "/" in w:
            if (w.endswith("/") or w.endswith(PATH_EXT) or w.endswith(".*")) and \
                    not t.path_exists(w, strict=False):
                self.problem(doc, line, "path", word, "no tracked path ends so")
        elif w.endswith(SOURCE_EXT):
            if not t.path_exists(w, strict=False):
                self.problem(doc, line, "path", word, "no tracked file of that name")

    def check_command(self, doc, line, cmds, context):
        t = self.tree
        for words in cmds:
            prog, prev = None, ""
            for raw in words:
                word = clean(raw) if not OPTION.match(raw) else raw
                after, prev = prev, word
                if after in ARG_PASS:
                    m = OPTION.match(word)
                    target = t.program(ARG_PASS[after])
                    if m and target and not t.has_option(target, m.group(0)):
                        self.problem(doc, line, "option", f"{target} {m.group(0)}",
                                     f"{target} does not list {m.group(0)}")
                    continue
                if "=" in word and OPTION.match(word) and word.split("=")[0] in ARG_PASS:
                    self.check_command(doc, line, [[ARG_PASS[word.split("=")[0]],
                                                    word.split("=", 1)[1]]], None)
                if word.split("/", 1)[0] in t.top and "/" in word:
                    if not t.path_exists(word, strict=True):
                        self.problem(doc, line, "path", word, "not a tracked path")
                if word == "--":
                    prog = FORWARDS.get(prog) if prog else None
                    continue
                p = None
                if not OPTION.match(word) and not (OPTION.match(after) and "=" not in after):
                    p = t.program(word)         # not the value of an option (--role fsw)
                if p:
                    prog = context = p
                    continue
                if os.path.basename(word) in EXTERNAL and prog is None:
                    prog = None
                    context = None
                    break
                m = OPTION.match(word)
                if m and prog and prog not in EXTERNAL:
                    opt = m.group(0)
                    if opt != "--help" and not t.has_option(prog, opt):
                        self.problem(doc, line, "option", f"{prog} {opt}",
                                     f"{prog} does not list {opt}")
            if words and os.path.basename(words[0]) in EXTERNAL:
                context = None
        return context


def load_allow(path):
    entries = []
    if path and os.path.exists(path):
        for n, raw in enumerate(read(path).splitlines(), 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            if "#" not in raw:
                raise SystemExit(f"{path}:{n}: an allow-list entry needs a reason (# ...)")
            doc, kind, ref = line.split(None, 2)
            entries.append((doc, kind, ref, n))
    return entries


def run(tree, docs, allow_path):
    checker = Checker(tree)
    for doc in docs:
        checker.check_doc(doc)
    allow = load_allow(allow_path)
    used = set()
    failures = []
    for doc, line, kind, ref, msg in checker.problems:
        hit = [a for a in allow if a[0] == doc and a[1] == kind and a[2] == ref]
        if hit:
            used.update(a[3] for a in hit)
        else:
            failures.append(f"{doc}:{line}: {kind}: `{ref}`: {msg}")
    for doc, kind, ref, n in allow:
        if n not in used:
            failures.append(f"{allow_path}:{n}: allow-list entry `{doc} {kind} {ref}` matches "
                            "nothing any more: remove it")
    return failures, len(checker.problems)


def self_test(tree):
    """The checker on a doc with one stale reference of each kind: exactly those four."""
    prog = "sim" if "sim" in tree.binaries else sorted(tree.binaries)[0]
    doc = ("# broken\n\nRun `sim/no_such_script.sh` and `" + prog + " --no-such-option 1`;"
           " the test `NoSuchSuite.NoSuchCase` checks it; `[fsw].no_such_key`.\n\n"
           "Fine: `sim/run_demo.sh`, `" + prog + " --help`, `" + tree.tests[0] + "`,"
           " `[fsw].rate_hz`.\n")
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "broken.md")   # absolute: read as it is, not under the root
        with open(path, "w") as f:
            f.write(doc)
        failures, _ = run(tree, [path], None)
    kinds = sorted(f.split(": ")[1] for f in failures)
    print("\n".join(failures))
    if kinds != ["key", "option", "path", "test"]:
        print(f"self-test: expected one path, option, test and key problem each, got {kinds}")
        return 1
    print("self-test: the four stale references were reported, nothing else")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--ctest", default="ctest")
    ap.add_argument("--allow")
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("docs", nargs="*")
    a = ap.parse_args()
    tree = Tree(os.path.abspath(a.root), a.bin, a.build, a.ctest)
    if a.self_test:
        return self_test(tree)
    docs = a.docs or ["README.md"] + sorted(
        "docs/" + f for f in os.listdir(os.path.join(tree.root, "docs")) if f.endswith(".md"))
    failures, found = run(tree, docs, a.allow)
    for f in failures:
        print(f)
    print(f"check_doc_references: {len(docs)} docs, {found} unresolved references, "
          f"{found - len([f for f in failures if 'allow-list' not in f])} allowed, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
