"""Parsers of ROS 2 .msg files and of the IDL subset of idl/*.idl, shared by msg_to_idl.py
and check_interfaces.py (Python 3, standard library only)."""

import os
import re

# .msg primitive -> the IDL type ROS 2's DDS middleware layers give it.
MSG_TO_IDL = {
    "bool": "boolean", "byte": "octet", "char": "char", "uint8": "octet", "int8": "char",
    "int16": "short", "uint16": "unsigned short", "int32": "long", "uint32": "unsigned long",
    "int64": "long long", "uint64": "unsigned long long", "float32": "float",
    "float64": "double", "string": "string",
}


class InterfaceError(Exception):
    """A file that does not parse: 'FILE:LINE: what'."""


class Field:
    def __init__(self, name, type_, where, array=None):
        self.name = name      # field name
        self.type = type_     # IDL spelling: "double", "sequence<double, 32>", "string<64>",
                              # "std_msgs::msg::dds_::Header_", ...
        self.array = array    # fixed array length, or None
        self.where = where    # "file:line"

    def spelled(self):
        return self.type + ("[%d]" % self.array if self.array is not None else "")


class Constant:
    def __init__(self, name, type_, value, where):
        self.name, self.type, self.value, self.where = name, type_, value, where


class Msg:
    def __init__(self, package, name, path):
        self.package, self.name, self.path = package, name, path
        self.fields, self.constants = [], []

    @property
    def dds_name(self):
        return "%s::msg::dds_::%s_" % (self.package, self.name)


_MSG_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
_CONST_NAME = re.compile(r"^[A-Z][A-Z0-9_]*$")
_MSG_TYPE = re.compile(r"^(?:(?P<pkg>[a-z][a-z0-9_]*)/)?(?P<base>[A-Za-z][A-Za-z0-9_]*)"
                       r"(?:<=(?P<sbound>\d+))?(?:\[(?P<arr>(?:<=)?\d*)\])?$")


def _idl_of_msg_type(text, package, where):
    m = _MSG_TYPE.match(text)
    if not m:
        raise InterfaceError("%s: cannot parse the type %r" % (where, text))
    base, pkg = m.group("base"), m.group("pkg")
    if pkg is None and base in MSG_TO_IDL:
        idl = MSG_TO_IDL[base]
        if m.group("sbound"):
            if base != "string":
                raise InterfaceError("%s: only strings take a bound (<=N): %r" % (where, text))
            idl = "string<%s>" % m.group("sbound")
    else:
        if m.group("sbound"):
            raise InterfaceError("%s: a message type takes no bound: %r" % (where, text))
        if pkg is None:
            if base == "Header":
                pkg = "std_msgs"
            else:
                pkg = package
        idl = "%s::msg::dds_::%s_" % (pkg, base)
    arr = m.group("arr")
    if arr is None:
        return idl, None
    if arr == "":
        return "sequence<%s>" % idl, None
    if arr.startswith("<="):
        return "sequence<%s, %s>" % (idl, arr[2:]), None
    return idl, int(arr)


def parse_msg(path, package):
    """The fields and constants of one .msg file."""
    name = os.path.splitext(os.path.basename(path))[0]
    msg = Msg(package, name, path)
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for number, raw in enumerate(lines, 1):
        where = "%s:%d" % (path, number)
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 1)
        if len(parts) != 2:
            raise InterfaceError("%s: expected 'TYPE NAME', got %r" % (where, line))
        type_text, rest = parts
        if "=" in rest:  # a constant: TYPE NAME=VALUE
            cname, value = [s.strip() for s in rest.split("=", 1)]
            if not _CONST_NAME.match(cname):
                raise InterfaceError("%s: constant name %r is not UPPER_CASE" % (where, cname))
            if type_text not in MSG_TO_IDL or type_text == "string":
                raise InterfaceError("%s: constant %s: type %r is no integer or float type"
                                     % (where, cname, type_text))
            try:
                number_value = int(value) if type_text not in ("float32", "float64") else float(value)
            except ValueError:
                raise InterfaceError("%s: constant %s: %r is no %s" % (where, cname, value, type_text))
            msg.constants.append(Constant(cname, type_text, number_value, where))
            continue
        fields = rest.split()
        if len(fields) != 1:
            raise InterfaceError("%s: default values are not supported here: %r" % (where, line))
        fname = fields[0]
        if not _MSG_NAME.match(fname) or "__" in fname or fname.endswith("_"):
            raise InterfaceError("%s: field name %r is not a ROS 2 field name" % (where, fname))
        idl, arr = _idl_of_msg_type(type_text, package, where)
        msg.fields.append(Field(fname, idl, where, arr))
    return msg


def parse_package(package_dir):
    """Every msg/*.msg of the package at `package_dir` (named after the directory)."""
    package = os.path.basename(os.path.normpath(package_dir))
    msg_dir = os.path.join(package_dir, "msg")
    if not os.path.isdir(msg_dir):
        raise InterfaceError("%s: no msg/ directory" % package_dir)
    return [parse_msg(os.path.join(msg_dir, n), package)
            for n in sorted(os.listdir(msg_dir)) if n.endswith(".msg")]


# ---- IDL (the subset the project's files use) ----

_TOKEN = re.compile(r"\s*(?:(?P<id>[A-Za-z_][A-Za-z0-9_]*(?:::[A-Za-z_][A-Za-z0-9_]*)*)"
                    r"|(?P<num>-?\d+)|(?P<sym>[{};<>,\[\]=]))")


def _tokens(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    out = []
    for number, raw in enumerate(text.split("\n"), 1):
        line = raw.split("//", 1)[0]
        pos = 0
        while True:
            m = _TOKEN.match(line, pos)
            if not m:
                if line[pos:].strip():
                    raise InterfaceError("%s:%d: cannot parse %r" % (path, number, line[pos:].strip()))
                break
            pos = m.end()
            out.append((m.group(m.lastgroup), "%s:%d" % (path, number)))
    return out


class Struct:
    def __init__(self, name, where):
        self.name, self.where, self.fields = name, where, []


class Enum:
    def __init__(self, name, where):
        self.name, self.where, self.values = name, where, []


def parse_idl(path):
    """(structs, enums) of an IDL file, each a dict by fully scoped name ("a::b::C")."""
    toks = _tokens(path)
    structs, enums = {}, {}
    i = 0
    scope = []

    def expect(value):
        nonlocal i
        if i >= len(toks) or toks[i][0] != value:
            got = toks[i] if i < len(toks) else ("end of file", path)
            raise InterfaceError("%s: expected %r, got %r" % (got[1], value, got[0]))
        i += 1

    def type_spec():
        nonlocal i
        t, where = toks[i]
        if t == "unsigned":
            i += 1
            nxt = toks[i][0]
            if nxt == "long" and toks[i + 1][0] == "long":
                i += 2
                return "unsigned long long"
            i += 1
            return "unsigned " + nxt
        if t == "long" and toks[i + 1][0] == "long":
            i += 2
            return "long long"
        if t == "sequence":
            i += 1
            expect("<")
            inner = type_spec()
            bound = None
            if toks[i][0] == ",":
                i += 1
                bound = toks[i][0]
                i += 1
            expect(">")
            return "sequence<%s%s>" % (inner, ", " + bound if bound else "")
        if t == "string" and i + 1 < len(toks) and toks[i + 1][0] == "<":
            i += 2
            bound = toks[i][0]
            i += 1
            expect(">")
            return "string<%s>" % bound
        i += 1
        return t

    def qualify(t):
        if "::" in t:
            return t
        for depth in range(len(scope), 0, -1):  # innermost scope first
            cand = "::".join(scope[:depth] + [t])
            if cand in structs or cand in enums:
                return cand
        return t

    while i < len(toks):
        t, where = toks[i]
        if t == "module":
            scope.append(toks[i + 1][0])
            i += 2
            expect("{")
        elif t == "}":
            if not scope:
                raise InterfaceError("%s: unbalanced '}'" % where)
            scope.pop()
            i += 1
            expect(";")
        elif t == "struct":
            name = "::".join(scope + [toks[i + 1][0]])
            s = Struct(name, where)
            i += 2
            expect("{")
            while toks[i][0] != "}":
                fwhere = toks[i][1]
                ftype = qualify(type_spec())
                fname = toks[i][0]
                i += 1
                arr = None
                if toks[i][0] == "[":
                    arr = int(toks[i + 1][0])
                    i += 2
                    expect("]")
                expect(";")
                s.fields.append(Field(fname, ftype, fwhere, arr))
            i += 1
            expect(";")
            structs[name] = s
        elif t == "enum":
            name = "::".join(scope + [toks[i + 1][0]])
            e = Enum(name, where)
            i += 2
            expect("{")
            while toks[i][0] != "}":
                e.values.append(toks[i][0])
                i += 1
                if toks[i][0] == ",":
                    i += 1
            i += 1
            expect(";")
            enums[name] = e
        elif t == "const":
            while toks[i][0] != ";":
                i += 1
            i += 1
        else:
            raise InterfaceError("%s: unexpected %r" % (where, t))
    if scope:
        raise InterfaceError("%s: module %s is not closed" % (path, "::".join(scope)))
    return structs, enums
