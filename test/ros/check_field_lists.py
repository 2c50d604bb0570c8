#!/usr/bin/env python3
"""Every field of the core's config structs must appear in the nodes' field lists
(nodes/*_fields.hpp), or it cannot be set from config/*.yaml. C++ has no reflection, so this
reads the headers: a field is a `type name = default;`, `type name{...};` or `type name;` line of the struct.
Usage: check_field_lists.py <repo root>"""
import glob
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "."
fields = "".join(open(f).read() for f in glob.glob(root + "/nodes/*_fields.hpp"))
headers = "".join(open(f).read()
                  for f in glob.glob(root + "/include/haptic_exploration/**/*.hpp", recursive=True))
# Fields deliberately not exposed (no YAML form): a light direction vector and a colour.
not_exposed = {("RgbdCameraParams", "light_direction_world"),
               ("RgbdCameraParams", "background_color")}
problems = 0
for struct, body in re.findall(r"void visitFields\(V& v, (\w+)& p\) \{(.*?)\n\}", fields, re.S):
    m = re.search(r"struct " + struct + r" \{(.*?)\n\};", headers, re.S)
    if not m:
        print("%s: struct not found in include/" % struct)
        problems += 1
        continue
    declared = re.findall(r"^\s+[A-Za-z_:<>0-9]+\s+([a-z_A-Z0-9]+)\s*(?:=|\{|;)", m.group(1), re.M)
    listed = set(re.findall(r"p\.(\w+)", body))
    for name in declared:
        if name not in listed and (struct, name) not in not_exposed:
            print("%s::%s is not in a field list (nodes/*_fields.hpp)" % (struct, name))
            problems += 1
    for name in listed - set(declared):
        print("%s::%s is listed but not declared" % (struct, name))
        problems += 1
print("field lists: %d problem(s)" % problems)
sys.exit(1 if problems else 0)
