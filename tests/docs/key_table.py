"""docs/input.md's key table is the output of `onion keys`, character for character: a key
added or changed in the registry without regenerating the table fails here.
usage: key_table.py --onion ONION --doc docs/input.md
To regenerate: replace the table after "Every key (this table is the output of `onion keys`):"
with the output of `onion keys`.
"""
import argparse
import subprocess
import sys

p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--doc", required=True)
args = p.parse_args()
table = subprocess.run([args.onion, "keys"], check=True, capture_output=True, text=True).stdout.strip()
readme = open(args.doc, encoding="utf-8").read()
heading = "Every key (this table is the output of `onion keys`):\n"
start = readme.index(heading) + len(heading)
end = readme.index("\n## ", start)
documented = readme[start:end].strip()
if documented != table:
    old, new = documented.splitlines(), table.splitlines()
    missing = [line for line in new if line not in old]
    stale = [line for line in old if line not in new]
    print(f"{args.doc}: key table differs from `onion keys`: {len(missing)} rows missing, {len(stale)} stale")
    for line in missing[:10]:
        print("  missing:", line)
    for line in stale[:10]:
        print("  stale:  ", line)
    sys.exit(1)
print(f"{args.doc}: key table matches `onion keys` ({len(table.splitlines())} lines)")
