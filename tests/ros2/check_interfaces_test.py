#!/usr/bin/env python3
"""The interface checker and the .msg -> IDL converter on copies of the repository's files,
intact and broken one way at a time: each break must be found and named."""

import io
import os
import re
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(ROOT, "ros2", "tools")
sys.path.insert(0, TOOLS)
import check_interfaces  # noqa: E402
from interfaces import InterfaceError, parse_idl  # noqa: E402
import msg_to_idl  # noqa: E402


class Copy:
    """The .msg packages and both IDL files, copied into a temporary directory."""

    def __init__(self, tmp):
        self.teleop = os.path.join(tmp, "teleop_msgs")
        shutil.copytree(os.path.join(ROOT, "ros2", "teleop_msgs"), self.teleop)
        self.packages = [self.teleop]
        for p in ("builtin_interfaces", "std_msgs", "geometry_msgs"):
            dst = os.path.join(tmp, p)
            shutil.copytree(os.path.join(HERE, "ros_msgs", p), dst)
            self.packages.append(dst)
        self.ros_idl = os.path.join(tmp, "ros2.idl")
        self.native_idl = os.path.join(tmp, "teleop.idl")
        shutil.copy(os.path.join(ROOT, "idl", "ros2", "teleop_msgs.idl"), self.ros_idl)
        shutil.copy(os.path.join(ROOT, "idl", "teleop.idl"), self.native_idl)

    def msg(self, name):
        return os.path.join(self.teleop, "msg", name + ".msg")

    def edit(self, path, old, new):
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if old not in text:
            raise AssertionError("%r not in %s: the test no longer breaks what it meant to" % (old, path))
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace(old, new, 1))

    def check(self):
        return check_interfaces.check(self.packages, self.ros_idl, self.native_idl)


class CheckerTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="check_interfaces_")
        self.copy = Copy(self.tmp)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def assertMismatch(self, pattern):
        with self.assertRaises(check_interfaces.Mismatch) as cm:
            self.copy.check()
        self.assertRegex(str(cm.exception), pattern)

    def test_the_repository_agrees(self):
        n = self.copy.check()
        # 7 topics; every .msg field, every ROS 2 IDL field and constant is counted once.
        self.assertGreater(n, 150)

    def test_a_renamed_msg_field(self):
        self.copy.edit(self.copy.msg("HandState"), "float64[<=32] joints", "float64[<=32] joint")
        self.assertMismatch(r"HandState\.msg:\d+: field \d+ of teleop_msgs::msg::dds_::HandState_ "
                            r"is joint, the ROS 2 IDL has joints")

    def test_a_msg_bound(self):
        self.copy.edit(self.copy.msg("HandCommand"), "float64[<=32] joints", "float64[<=16] joints")
        self.assertMismatch(r"HandCommand\.msg:\d+: field joints .* is sequence<double, 16> in the "
                            r"\.msg, sequence<double, 32> in the ROS 2 IDL")

    def test_a_fixed_array_length(self):
        self.copy.edit(self.copy.msg("HandCommand"), "float64[9] alpha", "float64[8] alpha")
        self.assertMismatch(r"field alpha .* is double\[8\] in the \.msg, double\[9\]")

    def test_an_enum_field_type(self):
        self.copy.edit(self.copy.msg("ArmState"), "uint8 status ", "int32 status ")
        self.assertMismatch(r"ArmState\.msg:\d+: field status .* is long in the \.msg, octet")

    def test_a_missing_msg_file(self):
        os.remove(self.copy.msg("CollectPrompt"))
        self.assertMismatch(r"struct teleop_msgs::msg::dds_::CollectPrompt_ has no \.msg file")

    def test_a_missing_standard_message(self):
        shutil.rmtree(os.path.join(self.tmp, "geometry_msgs"))
        self.copy.packages = [p for p in self.copy.packages if not p.endswith("geometry_msgs")]
        self.assertMismatch(r"geometry_msgs::msg::dds_::P\w+_ has no \.msg file")

    def test_fields_swapped_in_msg_and_ros_idl_alike(self):
        # Consistent with each other, no longer with the project's order.
        self.copy.edit(self.copy.msg("WristPose"), "geometry_msgs/Pose pose", "bool deadmanX")
        self.copy.edit(self.copy.msg("WristPose"), "bool deadman ", "geometry_msgs/Pose pose ")
        self.copy.edit(self.copy.msg("WristPose"), "bool deadmanX", "bool deadman")
        self.copy.edit(self.copy.ros_idl, "geometry_msgs::msg::dds_::Pose_ pose;\n        boolean deadman;",
                       "boolean deadman;\n        geometry_msgs::msg::dds_::Pose_ pose;")
        self.assertMismatch(r"field 5 of teleop_msgs::msg::dds_::WristPose_ is boolean deadman, the "
                            r"project's teleop::WristPose has geometry_msgs::msg::dds_::Pose_ pose")

    def test_a_field_added_to_the_project_only(self):
        self.copy.edit(self.copy.native_idl, "boolean engaged;", "boolean engaged;\n    double gain;")
        self.assertMismatch(r"field gain of teleop::ArmCommand is not in the ROS 2 IDL's "
                            r"teleop_msgs::msg::dds_::ArmCommand_")

    def test_a_header_field_added_to_the_project(self):
        self.copy.edit(self.copy.native_idl, "string<64> source;", "string<64> source;\n    long epoch;")
        self.assertMismatch(r"teleop_msgs::msg::dds_::\w+_ is .*, the project's .* has long epoch")

    def test_a_constant_value(self):
        self.copy.edit(self.copy.msg("HandState"), "uint8 HAND_OK=1", "uint8 HAND_OK=2")
        self.assertMismatch(r"HandState\.msg:\d+: constant HAND_OK is uint8 2, the project's "
                            r"enumerator is 1")

    def test_an_enumerator_added_to_the_project(self):
        self.copy.edit(self.copy.native_idl, "ARM_FAULT ", "ARM_FAULT, ARM_ESTOP ")
        self.assertMismatch(r"ArmState\.msg: no constant ARM_ESTOP \(5\) of ArmState")

    def test_a_constant_the_project_does_not_have(self):
        self.copy.edit(self.copy.msg("GloveSample"), "uint8 GLOVE_JOINT_ANGLES20=1",
                       "uint8 GLOVE_JOINT_ANGLES20=1\nuint8 GLOVE_OTHER=2")
        self.assertMismatch(r"GloveSample\.msg:\d+: constant GLOVE_OTHER is no enumerator")

    def test_a_topic_type_missing_from_the_ros_idl(self):
        self.copy.edit(self.copy.native_idl, "struct CollectPrompt {", "struct CollectPrompt2 {")
        self.assertMismatch(r"topic type teleop::CollectPrompt2 has no "
                            r"teleop_msgs::msg::dds_::CollectPrompt2_")

    def test_a_msg_that_does_not_parse(self):
        self.copy.edit(self.copy.msg("ArmCommand"), "bool engaged", "bool Engaged")
        with self.assertRaises(InterfaceError) as cm:
            self.copy.check()
        self.assertRegex(str(cm.exception), r"ArmCommand\.msg:\d+: field name 'Engaged'")

    def test_the_command_line(self):
        script = os.path.join(TOOLS, "check_interfaces.py")
        args = [sys.executable, script, "--ros-idl", self.copy.ros_idl, "--native-idl",
                self.copy.native_idl]
        for p in self.copy.packages:
            args += ["--msg-package", p]
        ok = subprocess.run(args, capture_output=True, text=True)
        self.assertEqual(ok.returncode, 0, ok.stderr)
        self.assertRegex(ok.stdout, r"ok, \d+ fields and constants agree")
        self.copy.edit(self.copy.msg("HandState"), "uint32 command_writers", "uint64 command_writers")
        bad = subprocess.run(args, capture_output=True, text=True)
        self.assertEqual(bad.returncode, 1)
        self.assertIn("MISMATCH", bad.stderr)
        self.assertIn("command_writers", bad.stderr)
        usage = subprocess.run([sys.executable, script, "--bogus"], capture_output=True, text=True)
        self.assertEqual(usage.returncode, 2)


class ConverterTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="msg_to_idl_")
        self.copy = Copy(self.tmp)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_its_idl_is_the_shipped_ros_idl(self):
        # The converter, a second reading of the .msg files, gives the structs and fields of
        # idl/ros2/teleop_msgs.idl.
        out = os.path.join(self.tmp, "from_msg.idl")
        with open(out, "w", encoding="utf-8") as f:
            f.write(msg_to_idl.generate(self.copy.packages))
        generated, _ = parse_idl(out)
        shipped, _ = parse_idl(self.copy.ros_idl)
        self.assertEqual(sorted(generated), sorted(shipped))
        for name, s in shipped.items():
            self.assertEqual([(f.name, f.spelled()) for f in generated[name].fields],
                             [(f.name, f.spelled()) for f in s.fields], name)
        with open(out, encoding="utf-8") as f:
            text = f.read()
        self.assertIn("const octet HAND_UNCONFIRMED = 6;", text)
        # Dependencies first: Time before Header before the topics.
        self.assertLess(text.index("struct Time_"), text.index("struct Header_"))
        self.assertLess(text.index("struct Header_"), text.index("struct HandState_"))

    def test_an_unknown_type_is_named(self):
        self.copy.edit(self.copy.msg("WristPose"), "geometry_msgs/Pose pose", "geometry_msgs/Twist pose")
        script = os.path.join(TOOLS, "msg_to_idl.py")
        out = os.path.join(self.tmp, "x.idl")
        r = subprocess.run([sys.executable, script, "--out", out] + self.copy.packages,
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"WristPose\.msg:\d+: type geometry_msgs::msg::dds_::Twist_ is "
                                   r"in none of the packages given")
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
