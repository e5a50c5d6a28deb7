#!/usr/bin/env python3
"""Adds the DDS Security properties of one identity to a teleop-dds QoS file.

    secure_qos.py --dir DIR --identity NAME --base QOS.xml --out FILE [--peer ADDR]... [--need-peer | --local]

Copies QOS.xml (any file of config/qos/, or one of the launch scripts' filled copies) to FILE
with the participant profile "teleop_participant" given the properties that switch on
authentication (builtin.PKI-DH), access control (builtin.Access-Permissions) and encryption
(builtin.AES-GCM-GMAC), with absolute file:// paths into DIR, the directory that
teleop-security.sh generate made (or a host's bundle of it). Writer and reader profiles are
left as they are, so every transport, discovery and delay profile can be secured.

A base that discovers by UDP multicast (default.xml, lan_multicast.xml, ...) is secured with
unicast discovery instead: Fast DDS 2.9 sometimes never authenticates a peer whose
announcement reaches it twice at once, by multicast and by unicast (two receive threads race
on the same participant data, and the handshake is never started). The copy announces to
127.0.0.1 and to each --peer ADDR (the other host), on the well-known discovery ports of
participant indices 0..9 (docs/security.md, "Discovery"). Without --peer it says on stderr
that the copy discovers on this host only, unless --local (the demo) says that is meant;
--need-peer refuses such a base without --peer (the launch scripts of two hosts). Bases with
locators or initial peers of their own, or a discovery server, are left as they are, and so
are bases on other transports (shared memory, Fast DDS's builtin transports), with a note on
stderr.
Exit: 0 written; 1 a file is missing or the base cannot be secured (one line on stderr).
"""

import argparse
import ipaddress
import os
import sys
import tempfile
import xml.etree.ElementTree as ET

NS = "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"
PARTICIPANT_PROFILE = "teleop_participant"
# Participant indices a unicast announcement reaches on each initial peer (Fast DDS: 4).
INITIAL_PEERS_RANGE = 10


def fail(msg):
    print(f"secure_qos: FAILED: {msg}", file=sys.stderr)
    sys.exit(1)


def tag(name, ns):
    return f"{{{ns}}}{name}" if ns else name


def multicast_discovery(profiles, rtps, ns):
    """How the participant discovers: ("own", None) with locators, initial peers or a discovery
    server of its own; ("udp", descriptors) by the default multicast locator over UDPv4 alone
    (its transport descriptors); ("other", None) by multicast over other transports."""
    builtin = rtps.find(tag("builtin", ns))
    if builtin is not None:
        protocol = builtin.findtext(f"{tag('discovery_config', ns)}/{tag('discoveryProtocol', ns)}")
        if protocol is not None and protocol.strip().upper() != "SIMPLE":
            return "own", None
        for own in ("metatrafficUnicastLocatorList", "metatrafficMulticastLocatorList",
                    "initialPeersList"):
            if builtin.find(tag(own, ns)) is not None:
                return "own", None
    if (rtps.findtext(tag("useBuiltinTransports", ns)) or "true").strip().lower() != "false":
        return "other", None  # Fast DDS's builtin UDPv4 and shared memory
    ids = [t.text.strip() for t in rtps.findall(f"{tag('userTransports', ns)}/{tag('transport_id', ns)}")
           if t.text]
    descriptors = []
    for d in profiles.findall(f"{tag('transport_descriptors', ns)}/{tag('transport_descriptor', ns)}"):
        if (d.findtext(tag("transport_id", ns)) or "").strip() in ids:
            descriptors.append(d)
    if not ids or len(descriptors) != len(ids):
        return "other", None
    if any((d.findtext(tag("type", ns)) or "").strip() != "UDPv4" for d in descriptors):
        return "other", None
    return "udp", descriptors


def to_unicast_discovery(rtps, descriptors, ns, peers):
    """Discovery by unicast: a discovery locator of our own on every interface (port 0: the
    well-known port of this participant's index) in place of the multicast one, and
    announcements to this host and to each peer."""
    for d in descriptors:
        r = d.find(tag("maxInitialPeersRange", ns))
        if r is None:
            r = ET.SubElement(d, tag("maxInitialPeersRange", ns))
        try:
            kept = int((r.text or "").strip())
        except ValueError:
            kept = 0
        r.text = str(max(kept, INITIAL_PEERS_RANGE))
    builtin = rtps.find(tag("builtin", ns))
    if builtin is None:
        builtin = ET.Element(tag("builtin", ns))
        rtps.insert(0, builtin)
    builtin.append(ET.Comment(
        " Secured: discovery by unicast, not multicast (deploy/security/secure_qos.py; "
        "docs/security.md, Discovery) "))

    def locator_list(name, addresses):
        lst = ET.SubElement(builtin, tag(name, ns))
        for address in addresses:
            loc = ET.SubElement(lst, tag("locator", ns))
            ET.SubElement(ET.SubElement(loc, tag("udpv4", ns)), tag("address", ns)).text = address

    locator_list("metatrafficUnicastLocatorList", ["0.0.0.0"])
    locator_list("initialPeersList", ["127.0.0.1"] + peers)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--identity", required=True)
    ap.add_argument("--base", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--peer", action="append", default=[],
                    help="another host's IPv4 address, for a base that discovers by multicast")
    ap.add_argument("--need-peer", action="store_true",
                    help="refuse a base that discovers by multicast when no --peer is given")
    ap.add_argument("--local", action="store_true",
                    help="every participant is on this host (the demo): no --peer, no note")
    a = ap.parse_args()
    if a.local and (a.peer or a.need_peer):
        fail("--local is for one host: not with --peer or --need-peer")
    peers = []
    for peer in a.peer:
        try:
            address = ipaddress.IPv4Address(peer)
        except ValueError:
            fail(f"--peer '{peer}': expected an IPv4 address (Fast DDS initial peers take "
                 f"addresses, not names)")
        if address.is_multicast or address.is_unspecified or peer == "255.255.255.255":
            fail(f"--peer '{peer}': expected the other host's own address (not a multicast, "
                 f"broadcast or unspecified one)")
        if peer != "127.0.0.1" and peer not in peers:
            peers.append(peer)

    sec = os.path.realpath(a.dir)
    files = {
        "ca": os.path.join(sec, "ca", "ca.pem"),
        "governance": os.path.join(sec, "governance.p7s"),
        "cert": os.path.join(sec, "identities", a.identity, "cert.pem"),
        "key": os.path.join(sec, "identities", a.identity, "key.pem"),
        "permissions": os.path.join(sec, "identities", a.identity, "permissions.p7s"),
    }
    for what, path in files.items():
        if not os.path.isfile(path):
            fail(f"identity '{a.identity}': {what} file {path} is missing "
                 f"(deploy/security/teleop-security.sh generate --dir {a.dir})")
        if not os.access(path, os.R_OK):
            fail(f"identity '{a.identity}': {what} file {path} is not readable by this user")

    try:
        parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
        tree = ET.parse(a.base, parser)
    except (OSError, ET.ParseError) as e:
        fail(f"{a.base}: {e}")
    root = tree.getroot()
    ns = NS if root.tag.startswith("{" + NS + "}") else ""
    profiles = root.find(tag("profiles", ns))
    if profiles is None:
        fail(f"{a.base}: no <profiles> element")
    participant = None
    for p in profiles.findall(tag("participant", ns)):
        if p.get("profile_name") == PARTICIPANT_PROFILE:
            participant = p
    if participant is None:
        fail(f"{a.base}: no participant profile '{PARTICIPANT_PROFILE}' to secure")
    rtps = participant.find(tag("rtps", ns))
    if rtps is None:
        rtps = ET.SubElement(participant, tag("rtps", ns))
    policy = rtps.find(tag("propertiesPolicy", ns))
    if policy is None:
        policy = ET.SubElement(rtps, tag("propertiesPolicy", ns))
    props = policy.find(tag("properties", ns))
    if props is None:
        props = ET.SubElement(policy, tag("properties", ns))
    for prop in props.findall(tag("property", ns)):
        name = prop.findtext(tag("name", ns)) or ""
        if name.startswith("dds.sec."):
            fail(f"{a.base}: participant profile already has security property {name}")

    discovery, descriptors = multicast_discovery(profiles, rtps, ns)
    if discovery == "other":
        print(f"secure_qos: note: {a.base} discovers by multicast over transports other than "
              f"UDPv4 alone; left as it is (the race of docs/security.md, \"Discovery\", may occur "
              f"there: a secured peer that is never authenticated)", file=sys.stderr)
    if discovery == "udp":
        if a.need_peer and not peers:
            fail(f"{a.base} discovers by multicast, and a secured participant discovers by unicast "
                 f"(Fast DDS 2.9 can miss a peer it hears both ways; docs/security.md): give the "
                 f"other host's address (--peer ADDR)")
        if not peers and not a.local:
            print(f"secure_qos: note: {a.base} discovers by multicast; the secured copy discovers "
                  f"by unicast, on this host only (127.0.0.1): give --peer ADDR for each other "
                  f"host (docs/security.md, \"Discovery\")", file=sys.stderr)
        to_unicast_discovery(rtps, descriptors, ns, peers)

    def uri(path):
        return "file://" + path

    pki = "dds.sec.auth.builtin.PKI-DH."
    perm = "dds.sec.access.builtin.Access-Permissions."
    values = [
        ("dds.sec.auth.plugin", "builtin.PKI-DH"),
        (pki + "identity_ca", uri(files["ca"])),
        (pki + "identity_certificate", uri(files["cert"])),
        (pki + "private_key", uri(files["key"])),
        ("dds.sec.access.plugin", "builtin.Access-Permissions"),
        (perm + "permissions_ca", uri(files["ca"])),
        (perm + "governance", uri(files["governance"])),
        (perm + "permissions", uri(files["permissions"])),
        ("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"),
    ]
    props.append(ET.Comment(f" DDS Security of identity '{a.identity}' "
                            f"(deploy/security/secure_qos.py; docs/security.md) "))
    for name, value in values:
        prop = ET.SubElement(props, tag("property", ns))
        ET.SubElement(prop, tag("name", ns)).text = name
        ET.SubElement(prop, tag("value", ns)).text = value

    if ns:
        ET.register_namespace("", ns)
    ET.indent(tree, space="  ")
    out = os.path.abspath(a.out)
    fd, tmp = tempfile.mkstemp(prefix=".secure_qos.", dir=os.path.dirname(out))
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(f"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- {os.path.basename(a.base)} "
                    f"secured for identity '{a.identity}'; generated, do not edit -->\n"
                    .encode())
            tree.write(f, encoding="UTF-8", xml_declaration=False)
            f.write(b"\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except OSError as e:
        os.unlink(tmp)
        fail(f"{out}: {e}")


if __name__ == "__main__":
    main()
