"""Every relative link in the README, plugin/README.md and docs/ resolves to a file of the tree
(a #fragment aside; links to the web are not fetched), and the README stays short (at most 300
lines: the rest lives in docs/)."""
import glob
import os
import re

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
pages = [os.path.join(root, "README.md"), os.path.join(root, "plugin", "README.md")]
pages += sorted(glob.glob(os.path.join(root, "docs", "*.md")))
links, broken = 0, []
for page in pages:
    text = open(page, encoding="utf-8").read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # code blocks hold no links
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        links += 1
        path = os.path.normpath(os.path.join(os.path.dirname(page), target.split("#")[0]))
        if not os.path.exists(path):
            broken.append(f"{os.path.relpath(page, root)}: {target}")
print(f"{len(pages)} pages, {links} relative links, broken: {broken}")
assert not broken, broken
readme = open(pages[0], encoding="utf-8").read().count("\n")
print(f"README.md: {readme} lines")
assert readme <= 300, readme
