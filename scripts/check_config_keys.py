#!/usr/bin/env python3
"""Checks that every setting of fusion::EngineConfig has a configuration key.

Walks the EngineConfig struct tree in the project's headers (members with a scalar type:
double, int, bool, std::size_t, ...), builds each field's path ("compass.fit.grid_step_deg")
and compares with the NAV_CONFIG_KEY entries of fusion/src/config_keys.cpp. Prints the
fields without a key and the keys without a field; exit status 1 when there are any.
Usage: check_config_keys.py [PROJECT_DIR]
"""
import pathlib
import re
import sys

SCALARS = {"double", "float", "int", "bool", "unsigned", "std::size_t", "size_t",
           "std::uint32_t", "std::uint64_t", "std::int32_t", "std::int64_t"}
# Settings that are set through their own flags or code, not as config keys.
NOT_KEYS = {"declination_deg"}


def struct_bodies(root):
    """name -> body text of every `struct Name {...};` in the headers."""
    bodies = {}
    for h in root.glob("*/include/**/*.hpp"):
        text = h.read_text()
        for m in re.finditer(r"\bstruct\s+(\w+)\s*\{", text):
            depth, i = 1, m.end()
            while depth and i < len(text):
                depth += {"{": 1, "}": -1}.get(text[i], 0)
                i += 1
            bodies.setdefault(m.group(1), text[m.end():i - 1])
    return bodies


def members(body):
    """(type, name) of the data members declared at the top level of a struct body."""
    body = re.sub(r"//[^\n]*", "", body)
    out, depth, stmt = [], 0, ""
    for ch in body:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0:
                stmt = ""
            continue
        if depth:
            continue
        if ch == ";":
            s = " ".join(stmt.split())
            stmt = ""
            if "(" in s.split("=")[0] or s.startswith(("using", "static", "friend", "enum")):
                continue
            # "double a = 1, b = 2" declares two members.
            m = re.match(r"^([\w:<>]+)\s+(.*)$", s)
            if m:
                for decl in m.group(2).split(","):
                    name = re.match(r"\s*(\w+)", decl)
                    if name:
                        out.append((m.group(1), name.group(1)))
        else:
            stmt += ch
    return out


def paths(bodies, name, prefix=""):
    for typ, field in members(bodies[name]):
        t = typ.replace("const ", "").strip()
        if t in SCALARS:
            yield prefix + field
            continue
        t = t.split("::")[-1]  # gps::FixQualityConfig -> FixQualityConfig
        if t in bodies:
            yield from paths(bodies, t, prefix + field + ".")


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    bodies = struct_bodies(root)
    fields = {p for p in paths(bodies, "EngineConfig") if p not in NOT_KEYS}
    keys_text = (root / "fusion/src/config_keys.cpp").read_text()
    keys = set(re.findall(r"^\s*NAV_CONFIG_KEY\(([\w.]+)\)", keys_text, re.M))
    missing, extra = sorted(fields - keys), sorted(keys - fields)
    for f in missing:
        print(f"no configuration key for EngineConfig field {f}")
    for k in extra:
        print(f"configuration key {k} names no EngineConfig field")
    print(f"{len(fields)} fields, {len(keys)} keys")
    return 1 if missing or extra else 0


if __name__ == "__main__":
    sys.exit(main())
