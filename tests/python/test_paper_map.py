"""docs/paper_map.md stays true: every numbered equation of the paper, (1)-(45), has a row, and
every file and symbol a row names exists: a file under its path or in a domain folder of
src/core/, a Class::member in the files that declare the class, any other name in the sources.
"""
import glob
import os
import re

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
text = open(os.path.join(root, "docs", "paper_map.md"), encoding="utf-8").read()
sources = {}
for pattern in ("src/**/*.h", "src/**/*.cc", "plugin/**/*.h", "plugin/**/*.cc"):
    for path in glob.glob(os.path.join(root, pattern), recursive=True):
        sources[path] = open(path, encoding="utf-8").read()

covered, checked, missing = set(), 0, []
for line in text.splitlines():
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 4 or not cells[0].startswith("("):
        continue
    for a, b in re.findall(r"\((\d+)\)(?:-\((\d+)\))?", cells[0]):
        covered.update(range(int(a), int(b or a) + 1))
    for token in re.findall(r"`([^`]+)`", " ".join(cells[2:])):
        checked += 1
        if re.fullmatch(r"[\w/.]+\.(h|cc|py|md)", token):
            found = os.path.exists(os.path.join(root, token)) or glob.glob(
                os.path.join(root, "src", "core", "*", os.path.basename(token)))
        elif re.fullmatch(r"\w+::\w+", token):
            cls, member = token.split("::")
            declares = [s for s in sources.values()
                        if re.search(rf"\b(class|struct)\s+{cls}\b", s)]
            found = any(re.search(rf"\b{member}\b", s) for s in declares) or any(
                token in s for s in sources.values())
        elif re.fullmatch(r"\w+", token):
            found = any(re.search(rf"\b{token}\b", s) for s in sources.values())
        else:
            checked -= 1
            continue
        if not found:
            missing.append(token)
absent = sorted(set(range(1, 46)) - covered)
print(f"paper map: equations covered {len(covered & set(range(1, 46)))} of 45, "
      f"{checked} names checked, missing {missing}")
assert not absent, f"equations without a row: {absent}"
assert not missing, f"names the map gives that the sources lack: {missing}"
