#!/usr/bin/env bash
# Every reference in the documentation and in code comments resolves inside the repository.
#   scripts/check_docs_links.sh [ROOT]        (ROOT: default the repository this script is in)
# Checks, naming FILE:LINE for each one that does not resolve, and exits 1 if any does not:
#   - in README.md, firmware/README.md and docs/**/*.md: Markdown links
#     and images [text](path) and [text](path#anchor) (the path relative to the page; an anchor,
#     also one alone, must be a heading of the page it points to, as GitHub makes anchors), and
#     repository paths in the text or in `code spans` (a path whose first part is a top-level
#     file or folder of the repository, or one next to the page: `core/src/rocket_sim.cpp`,
#     `include/tvc/fw/hal.hpp` in firmware/README.md; globs must match a file; FILE:DESIGNATION
#     is checked as FILE);
#   - in every other text file (sources, scripts, CMake, TOML): each file name ending in .md that
#     is cited (docs/DESIGN.md, README.md) must exist, and a section cited right after a docs/
#     page by its quoted title (docs/DESIGN.md, "Frames"; docs/FORMATS.md ("Airframe file" and
#     "Scenario file")) must begin a heading of that page.
# Not checked: http(s) and mailto links, paths under build*/ or out/, files outside the
# repository (../shared/...), and tests/data/ (third-party files kept as they were published).
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
exec python3 - "$root" <<'PY'
import fnmatch, glob, os, re, subprocess, sys

root = os.path.abspath(sys.argv[1])
SKIP_PREFIXES = ('tests/data/', 'tests/docs_links/')  # third-party files; the checker's own fixture
TEXT_EXT = ('.cpp', '.hpp', '.h', '.c', '.cc', '.sh', '.py', '.cmake', '.toml', '.txt', '.ld',
            '.ini', '.yml', '.yaml', '.json')


def tracked_files():
    try:
        out = subprocess.run(['git', '-C', root, 'ls-files', '-co', '--exclude-standard'],
                             check=True, capture_output=True, text=True).stdout.split('\n')
        files = [f for f in out if f and os.path.isfile(os.path.join(root, f))]
        if files:
            return sorted(set(files))
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if x != '.git' and not x.startswith('build') and x != 'out']
        for n in names:
            files.append(os.path.relpath(os.path.join(d, n), root))
    return sorted(files)


files = [f for f in tracked_files() if not f.startswith(SKIP_PREFIXES)]
top = {p.split('/')[0] for p in files}
problems = []


def problem(path, line, msg):
    problems.append(f'{path}:{line}: {msg}')


def slug(heading):
    # GitHub's anchors: lower case, markup and punctuation dropped (but - and _), spaces to -.
    h = re.sub(r'!?\[([^\]]*)\]\([^)]*\)', r'\1', heading)
    h = h.replace('`', '').replace('*', '').strip().lower()
    h = re.sub(r'[^\w\- ]', '', h)
    return h.replace(' ', '-')


heading_cache = {}


def headings(rel):
    """(anchors, titles) of a Markdown page, repository-relative."""
    if rel not in heading_cache:
        anchors, titles, seen = set(), [], {}
        fence = False
        try:
            text = open(os.path.join(root, rel), encoding='utf-8').read().split('\n')
        except OSError:
            text = []
        for line in text:
            if line.startswith('```'):
                fence = not fence
                continue
            m = None if fence else re.match(r'^#{1,6}\s+(.*?)\s*#*\s*$', line)
            if m:
                titles.append(m.group(1).replace('`', ''))
                s = slug(m.group(1))
                n = seen.get(s, 0)
                seen[s] = n + 1
                anchors.add(s if n == 0 else f'{s}-{n}')
        heading_cache[rel] = (anchors, titles)
    return heading_cache[rel]


def exists(rel_path):
    p = os.path.normpath(os.path.join(root, rel_path))
    if not (p == root or p.startswith(root + os.sep)):
        return None  # outside the repository: not ours to check
    if any(c in rel_path for c in '*?['):
        return bool(glob.glob(p))
    return os.path.exists(p)


def check_path(page, lineno, ref, what):
    """A path cited on `page`: repository-relative or next to the page."""
    ref = ref.rstrip('.,;:)')
    if ':' in ref:
        ref = ref.split(':', 1)[0]  # FILE:DESIGNATION, FILE:LINE
    if not ref or ref.startswith(('/', '~', '$', '-', '../')) or '{' in ref or '<' in ref:
        return  # absolute, a variable, or relative to something else (the executable, ../shared)
    first = ref.split('/')[0]
    here = os.path.dirname(page)
    candidates = []
    if first in top:
        candidates.append(ref)
    if here and os.path.exists(os.path.join(root, here, first)):
        candidates.append(os.path.join(here, ref))
    if not candidates:
        return  # not a repository path (build/, out/, DIR/, PREFIX/, a command)
    if not any(exists(c) for c in candidates):
        problem(page, lineno, f'{what} {ref}: no such file or folder in the repository')


md_pages = [f for f in files if f.endswith('.md') and
            (f in ('README.md', 'firmware/README.md') or f.startswith('docs/'))]
LINK = re.compile(r'!?\[((?:[^\[\]]|\[[^\]]*\])*)\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
PATHLIKE = re.compile(r'(?<![\w./-])((?:\.\./|\./)?(?:[\w.+-]+/)+[\w.*+-]*)')

for page in md_pages:
    text = open(os.path.join(root, page), encoding='utf-8').read().split('\n')
    fence = False
    for n, line in enumerate(text, 1):
        if line.startswith('```'):
            fence = not fence
            continue
        if fence or line.startswith('<!--'):
            continue
        # code spans: paths only (a link inside backticks is code, not a link)
        spans = re.findall(r'`([^`]+)`', line)
        prose = re.sub(r'`[^`]*`', ' ', line)
        for m in LINK.finditer(prose):
            target = m.group(2)
            if re.match(r'^(https?:|mailto:)', target):
                continue
            path, _, anchor = target.partition('#')
            if path:
                rel = os.path.normpath(os.path.join(os.path.dirname(page), path))
                ok = exists(rel)
                if ok is None:
                    continue
                if not ok:
                    problem(page, n, f'link ({target}): {rel} does not exist')
                    continue
            else:
                rel = page
            if anchor and rel.endswith('.md') and os.path.isfile(os.path.join(root, rel)):
                if anchor not in headings(rel)[0]:
                    problem(page, n, f'link ({target}): {rel} has no heading with anchor #{anchor}')
        prose_wo_links = LINK.sub(lambda m: m.group(1), prose)
        for m in PATHLIKE.finditer(prose_wo_links):
            check_path(page, n, m.group(1), 'path')
        for s in spans:
            s = s.strip()
            if re.search(r'\s', s) or '/' not in s:
                continue
            check_path(page, n, s, 'path')

# Code comments (and any other text file): cited .md files, and the sections cited by title.
MDREF = re.compile(r'(?<![\w/.$\{-])((?:[\w.-]+/)*[\w.-]+\.md)\b')
PLACEHOLDERS = {'OUT.md', 'FILE.md', 'PAGE.md'}  # in usage lines: "-o OUT writes OUT.json, OUT.md"
TITLES = re.compile(r'^\)?(?:,\s*\(?|\s*\()\s*((?:"[^"\n]+"|\'[^\'\n]+\')(?:\s*(?:,|and|or)\s*(?:"[^"\n]+"|\'[^\'\n]+\'))*)')
for f in files:
    if f.endswith('.md') or not (f.endswith(TEXT_EXT) or f.startswith('.ci/') or
                                 os.path.basename(f) == 'CMakeLists.txt'):
        continue
    try:
        raw = open(os.path.join(root, f), encoding='utf-8').read()
    except (OSError, UnicodeDecodeError):
        continue
    if '.md' not in raw:
        continue
    # one flat text with the comment markers at line starts removed, so that a title may run on
    # to the next comment line; `starts` maps an offset back to its line
    flat, starts = [], []
    pos = 0
    for line in raw.split('\n'):
        starts.append(pos)
        body = re.sub(r'^\s*(//+|#+|\*+|;+)?\s?', '', line)
        flat.append(body)
        pos += len(body) + 1
    flat = '\n'.join(flat)

    def line_of(offset):
        lo, hi = 0, len(starts) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if starts[mid] <= offset:
                lo = mid
            else:
                hi = mid - 1
        return lo + 1

    for m in MDREF.finditer(flat):
        ref = m.group(1)
        if ref in PLACEHOLDERS:
            continue
        n = line_of(m.start())
        cands = [ref, os.path.join(os.path.dirname(f), ref)]
        found = [c for c in cands if exists(c)]
        if not found:
            problem(f, n, f'cites {ref}: no such file in the repository')
            continue
        rel = os.path.normpath(found[0])
        if not rel.startswith('docs/'):
            continue
        t = TITLES.match(flat[m.end():].replace('\n', ' '))
        if not t:
            continue
        titles = headings(rel)[1]
        for q in re.findall(r'"([^"]+)"|\'([^\']+)\'', t.group(1)):
            title = re.sub(r'\s+', ' ', q[0] or q[1]).strip().rstrip('.')
            if not any(h.startswith(title) for h in titles):
                problem(f, n, f'cites {ref}, "{title}": no such section there')

checked = len(md_pages)
for p in problems:
    print(p)
if problems:
    print(f'check_docs_links: {len(problems)} reference(s) that do not resolve '
          f'({checked} pages and the code comments checked)')
    sys.exit(1)
print(f'check_docs_links: every reference resolves ({checked} pages and the code comments)')
PY
