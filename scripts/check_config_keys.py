#!/usr/bin/env python3
"""Checks that every setting of fusion::EngineConfig has a configuration key.

Each settings struct declares its keys beside its fields (visitSettings with one
NAV_SETTING(v, field) per field, core/settings.hpp). Walks the EngineConfig struct tree in the
project's headers (members with a scalar type: double, int, bool, std::size_t, ...; and
groups, members whose type is another such struct) and, struct by struct, compares the fields
with the NAV_SETTING entries of its visitSettings. Prints the fields without a key and the keys
without a field, and the number of keys (the leaf paths, e.g. "compass.fit.rounds"); exit
status 1 when there are any.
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


def settings_of(body):
    """The fields a struct body's visitSettings names, in order (None without one)."""
    m = re.search(r"void\s+visitSettings\s*\(\s*V\s*&\s*v\s*\)\s*\{(.*?)\}", body, re.S)
    if not m:
        return None
    return re.findall(r"NAV_SETTING\(\s*v\s*,\s*(\w+)\s*\)", m.group(1))


def check(bodies, name, prefix, problems):
    """Checks struct `name` and its groups; returns the number of leaf keys under it."""
    fields, leaves = [], 0
    for typ, field in members(bodies[name]):
        t = typ.replace("const ", "").strip()
        if prefix == "" and field in NOT_KEYS:
            continue
        if t in SCALARS:
            fields.append(field)
            leaves += 1
            continue
        t = t.split("::")[-1]  # gps::FixQualityConfig -> FixQualityConfig
        if t in bodies:
            fields.append(field)
            leaves += check(bodies, t, prefix + field + ".", problems)
    named = settings_of(bodies[name])
    if named is None:
        problems.append(f"{name} ({prefix or 'EngineConfig'}) has no visitSettings")
        return leaves
    for f in fields:
        if f not in named:
            problems.append(f"no configuration key for {name} field {prefix}{f}")
    for k in named:
        if k not in fields:
            problems.append(f"configuration key {prefix}{k} names no {name} field")
    for k in set(named):
        if named.count(k) > 1:
            problems.append(f"configuration key {prefix}{k} named twice in {name}")
    return leaves


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    bodies = struct_bodies(root)
    problems = []
    keys = check(bodies, "EngineConfig", "", problems)
    for p in problems:
        print(p)
    print(f"{keys} keys, declared beside their fields; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
