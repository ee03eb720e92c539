"""The code map (docs/library.md) is the tree: its table names every folder of src/ (and no other), in
the order of the layers, and no file includes a header of a folder below it in that table (an
arrow that runs back up the layers).
usage: code_map.py --root SOURCE_DIR
"""
import argparse
import pathlib
import re
import sys

p = argparse.ArgumentParser()
p.add_argument("--root", required=True)
root = pathlib.Path(p.parse_args().root)
readme = (root / "docs" / "library.md").read_text(encoding="utf-8")
section = readme[readme.index("## Code map"):]
section = section[:section.find("\n## ", 1) if "\n## " in section[1:] else len(section)]
layers = re.findall(r"^\| `([a-z_]+)/` \|", section, flags=re.M)
folders = sorted(d.name for d in (root / "src").iterdir() if d.is_dir())
problems = []
if sorted(layers) != folders:
    problems.append(f"docs/library.md code map lists {sorted(layers)}, src/ holds {folders}")
rank = {name: k for k, name in enumerate(layers)}
for folder in folders:
    files = list((root / "src" / folder).rglob("*.[ch]pp")) + list((root / "include" / "onion" / folder).rglob("*.hpp"))
    for f in files:
        for target in re.findall(r'#include "onion/([a-z_]+)/', f.read_text(encoding="utf-8")):
            if target in rank and folder in rank and rank[target] > rank[folder]:
                problems.append(f"{f.relative_to(root)} includes onion/{target}/, listed after {folder} in the code map")
for line in problems:
    print(line)
sys.exit(1 if problems else 0)
