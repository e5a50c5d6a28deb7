#!/usr/bin/env python3
"""Checks, field by field, that the three descriptions of the ROS 2 mode's types agree:

  1. the .msg files (ros2/teleop_msgs/msg/*.msg, and the standard messages they use) against
     the ROS 2 wire IDL (idl/ros2/teleop_msgs.idl): the same structs, fields, order and types
     as ROS 2 derives from the .msg files;
  2. the ROS 2 wire IDL against the project's IDL (idl/teleop.idl): every topic type X has
     X_ with std_msgs/Header, then the Header's seq, origin_stamp_ns and source, then X's own
     fields in order, of the same types (enums as uint8, Pose as geometry_msgs/Pose);
  3. the .msg constants against the project's enums: one uint8 constant per enumerator, of
     its name and value.

  check_interfaces.py [--msg-package DIR]... [--ros-idl FILE] [--native-idl FILE]

Without options it checks the repository it lies in. Prints "ok" and the number of fields
checked, or the first mismatch (file:line and what differs) and exits 1; exit 2 on bad
arguments."""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from interfaces import InterfaceError, parse_idl, parse_package  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_PACKAGES = [os.path.join(ROOT, "ros2", "teleop_msgs")] + [
    os.path.join(ROOT, "tests", "ros2", "ros_msgs", p)
    for p in ("builtin_interfaces", "std_msgs", "geometry_msgs")]

HEADER = "std_msgs::msg::dds_::Header_"
POSE = "geometry_msgs::msg::dds_::Pose_"


class Mismatch(Exception):
    pass


def ros_name(native):
    """teleop::HandState -> teleop_msgs::msg::dds_::HandState_"""
    return "teleop_msgs::msg::dds_::%s_" % native.split("::")[-1]


def check_msgs_against_ros_idl(msgs, structs):
    count = 0
    by_name = {m.dds_name: m for m in msgs}
    for name, s in sorted(structs.items()):
        if name not in by_name:
            raise Mismatch("%s: struct %s has no .msg file" % (s.where, name))
    for name, m in sorted(by_name.items()):
        s = structs.get(name)
        if s is None:
            raise Mismatch("%s: %s/%s has no struct %s in the ROS 2 IDL"
                           % (m.path, m.package, m.name, name))
        for k in range(max(len(m.fields), len(s.fields))):
            f = m.fields[k] if k < len(m.fields) else None
            g = s.fields[k] if k < len(s.fields) else None
            if f is None:
                raise Mismatch("%s: field %s of %s is not in %s" % (g.where, g.name, name, m.path))
            if g is None:
                raise Mismatch("%s: field %s is not in the ROS 2 IDL's %s (%s)"
                               % (f.where, f.name, name, s.where))
            if f.name != g.name:
                raise Mismatch("%s: field %d of %s is %s, the ROS 2 IDL has %s (%s)"
                               % (f.where, k + 1, name, f.name, g.name, g.where))
            if f.spelled() != g.spelled():
                raise Mismatch("%s: field %s of %s is %s in the .msg, %s in the ROS 2 IDL (%s)"
                               % (f.where, f.name, name, f.spelled(), g.spelled(), g.where))
            count += 1
    return count


def native_as_ros(field, native_structs, native_enums):
    """The ROS 2 IDL spelling a project field must have."""
    t = field.type
    if t in native_enums:
        return "octet"
    if t == "teleop::Pose":
        return POSE
    if t.startswith("teleop::"):
        raise Mismatch("%s: field %s: the ROS 2 mode maps no %s" % (field.where, field.name, t))
    return t


def check_ros_idl_against_native(structs, native_structs, native_enums, msgs):
    count = 0
    header = native_structs.get("teleop::Header")
    if header is None:
        raise Mismatch("the project's IDL has no teleop::Header")
    consts = {m.dds_name: m for m in msgs}
    topics = [s for s in native_structs.values()
              if s.fields and s.fields[0].type == "teleop::Header"]
    for s in sorted(topics, key=lambda s: s.name):
        rname = ros_name(s.name)
        r = structs.get(rname)
        if r is None:
            raise Mismatch("%s: topic type %s has no %s in the ROS 2 IDL" % (s.where, s.name, rname))
        expected = [("header", HEADER, None, s.fields[0].where)]
        for hf in header.fields:
            if hf.name != "stamp_ns":  # carried by header.stamp
                expected.append((hf.name, hf.type, hf.array, hf.where))
        for f in s.fields[1:]:
            expected.append((f.name, native_as_ros(f, native_structs, native_enums), f.array,
                             f.where))
        for k in range(max(len(expected), len(r.fields))):
            e = expected[k] if k < len(expected) else None
            g = r.fields[k] if k < len(r.fields) else None
            if e is None:
                raise Mismatch("%s: field %s of %s is not in the project's %s (%s)"
                               % (g.where, g.name, rname, s.name, s.where))
            if g is None:
                raise Mismatch("%s: field %s of %s is not in the ROS 2 IDL's %s (%s)"
                               % (e[3], e[0], s.name, rname, r.where))
            spelled = e[1] + ("[%d]" % e[2] if e[2] is not None else "")
            if e[0] != g.name or spelled != g.spelled():
                raise Mismatch("%s: field %d of %s is %s %s, the project's %s has %s %s (%s)"
                               % (g.where, k + 1, rname, g.spelled(), g.name, s.name, spelled,
                                  e[0], e[3]))
            count += 1
        # Enumerators <-> the .msg constants.
        m = consts.get(rname)
        if m is None:
            raise Mismatch("%s: %s has no .msg file" % (r.where, rname))
        wanted = []
        for f in s.fields[1:]:
            if f.type in native_enums:
                wanted += [(v, i, native_enums[f.type].where)
                           for i, v in enumerate(native_enums[f.type].values)]
        have = {c.name: c for c in m.constants}
        for v, i, where in wanted:
            c = have.pop(v, None)
            if c is None:
                raise Mismatch("%s: no constant %s (%d) of %s (%s)" % (m.path, v, i, m.name, where))
            if c.type != "uint8" or c.value != i:
                raise Mismatch("%s: constant %s is %s %s, the project's enumerator is %d (%s)"
                               % (c.where, v, c.type, c.value, i, where))
            count += 1
        if have:
            c = sorted(have.values(), key=lambda c: c.where)[0]
            raise Mismatch("%s: constant %s is no enumerator of the project's %s"
                           % (c.where, c.name, s.name))
    return count


def check(packages, ros_idl, native_idl):
    msgs = []
    for p in packages:
        msgs += parse_package(p)
    structs, _ = parse_idl(ros_idl)
    native_structs, native_enums = parse_idl(native_idl)
    n = check_msgs_against_ros_idl(msgs, structs)
    n += check_ros_idl_against_native(structs, native_structs, native_enums, msgs)
    return n


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--msg-package", action="append", help="a package directory with msg/")
    parser.add_argument("--ros-idl", default=os.path.join(ROOT, "idl", "ros2", "teleop_msgs.idl"))
    parser.add_argument("--native-idl", default=os.path.join(ROOT, "idl", "teleop.idl"))
    args = parser.parse_args(argv)
    try:
        n = check(args.msg_package or DEFAULT_PACKAGES, args.ros_idl, args.native_idl)
    except (Mismatch, InterfaceError, OSError) as e:
        print("check_interfaces: MISMATCH: %s" % e, file=sys.stderr)
        return 1
    print("check_interfaces: ok, %d fields and constants agree" % n)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
