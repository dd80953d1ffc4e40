#!/usr/bin/env python3
"""hilsim's MAVLink message generator (Python 3 standard library only).

Reads a message-definition XML in MAVLink's schema (e.g.
src/mavlink/definitions/hilsim.xml) and writes one C++20 header with a struct
per message: constants kId/kName/kCrcExtra/kMinLen/kMaxLen/target offsets,
fields in XML order, encode() (all kMaxLen bytes, little-endian, wire order),
decode() (zero-fills a short payload), and visit() over the fields with their
metadata. The build runs it (add_custom_command) so the header always matches
the XML.

Wire order: fields outside <extensions/> stably sorted by element size
(8, 4, 2, 1 bytes), then the extension fields in XML order.
crc_extra: CRC-16/MCRF4XX over "NAME " and, per non-extension field in wire
order, "type " and "name " (plus the array length as one byte for arrays;
uint8_t_mavlink_version hashes as uint8_t), folded to (crc & 0xFF) ^ (crc >> 8).

usage: mavgen.py --xml hilsim.xml --out messages.h
"""

import argparse
import re
import sys
import xml.etree.ElementTree as ET

TYPE_SIZES = {
    "char": 1, "int8_t": 1, "uint8_t": 1, "uint8_t_mavlink_version": 1,
    "int16_t": 2, "uint16_t": 2,
    "int32_t": 4, "uint32_t": 4, "float": 4,
    "int64_t": 8, "uint64_t": 8, "double": 8,
}
CPP_TYPES = {
    "char": "char", "int8_t": "std::int8_t", "uint8_t": "std::uint8_t",
    "uint8_t_mavlink_version": "std::uint8_t",
    "int16_t": "std::int16_t", "uint16_t": "std::uint16_t",
    "int32_t": "std::int32_t", "uint32_t": "std::uint32_t", "float": "float",
    "int64_t": "std::int64_t", "uint64_t": "std::uint64_t", "double": "double",
}


class DefinitionError(Exception):
    pass


def x25_crc(data, crc=0xFFFF):
    for b in data:
        tmp = (b ^ (crc & 0xFF)) & 0xFF
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


class Field:
    def __init__(self, name, base_type, array_len, extension, units, enum, description):
        self.name = name
        self.base_type = base_type
        self.array_len = array_len  # 0 for a scalar
        self.extension = extension
        self.units = units
        self.enum = enum
        self.description = description
        self.offset = None

    @property
    def element_size(self):
        return TYPE_SIZES[self.base_type]

    @property
    def count(self):
        return self.array_len or 1

    @property
    def wire_size(self):
        return self.element_size * self.count

    def type_text(self):
        return self.base_type + ("[%d]" % self.array_len if self.array_len else "")

    def cpp_type(self):
        t = CPP_TYPES[self.base_type]
        return "std::array<%s, %d>" % (t, self.array_len) if self.array_len else t


class Message:
    def __init__(self, msgid, name, description, fields):
        self.msgid = msgid
        self.name = name
        self.description = description
        self.fields = fields  # XML order
        base = [f for f in fields if not f.extension]
        ext = [f for f in fields if f.extension]
        # sorted() is stable, so equal sizes keep their XML order
        self.wire_fields = sorted(base, key=lambda f: -f.element_size) + ext
        offset = 0
        for f in self.wire_fields:
            f.offset = offset
            offset += f.wire_size
        self.min_len = sum(f.wire_size for f in base)
        self.max_len = offset
        self.crc_extra = self._crc_extra(base)
        self.target_system_offset = self._target_offset("target_system")
        self.target_component_offset = self._target_offset("target_component")

    def _crc_extra(self, base):
        wire_base = [f for f in self.wire_fields if not f.extension]
        assert len(wire_base) == len(base)
        crc = x25_crc((self.name + " ").encode())
        for f in wire_base:
            hashed_type = "uint8_t" if f.base_type == "uint8_t_mavlink_version" else f.base_type
            crc = x25_crc((hashed_type + " ").encode(), crc)
            crc = x25_crc((f.name + " ").encode(), crc)
            if f.array_len:
                crc = x25_crc(bytes([f.array_len]), crc)
        return (crc & 0xFF) ^ (crc >> 8)

    def _target_offset(self, which):
        for f in self.wire_fields:
            if f.name == which:
                return f.offset
            # the generator rule: MANUAL_CONTROL's "target" is its target system
            if which == "target_system" and self.name == "MANUAL_CONTROL" and f.name == "target":
                return f.offset
        return -1

    @property
    def struct_name(self):
        return "".join(p[:1] + p[1:].lower() for p in self.name.split("_"))


def clean(text):
    return re.sub(r"\s+", " ", (text or "").strip())


def load_definitions(path):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise DefinitionError("%s: cannot parse: %s" % (path, e))
    messages = []
    seen_ids = {}
    for m in root.iter("message"):
        where = "%s: message %s" % (path, m.get("name"))
        try:
            msgid = int(m.get("id"))
        except (TypeError, ValueError):
            raise DefinitionError("%s: id %r is not an integer" % (where, m.get("id")))
        name = m.get("name") or ""
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", name):
            raise DefinitionError("%s: bad message name" % where)
        if msgid in seen_ids:
            raise DefinitionError("%s: id %d already used by %s" % (where, msgid, seen_ids[msgid]))
        seen_ids[msgid] = name
        fields = []
        in_ext = False
        for child in m:
            if child.tag == "extensions":
                in_ext = True
            elif child.tag == "field":
                fname = child.get("name") or ""
                ftype = child.get("type") or ""
                mt = re.fullmatch(r"([a-z0-9_]+)(?:\[(\d+)\])?", ftype)
                if not mt or mt.group(1) not in TYPE_SIZES:
                    raise DefinitionError("%s field %s: unknown type %r" % (where, fname, ftype))
                # the specification's names: snake_case, a few camelCase (CAMERA_SETTINGS.zoomLevel)
                if not re.fullmatch(r"[a-z_][A-Za-z0-9_]*", fname):
                    raise DefinitionError("%s: bad field name %r" % (where, fname))
                if any(f.name == fname for f in fields):
                    raise DefinitionError("%s: duplicate field %s" % (where, fname))
                array_len = int(mt.group(2)) if mt.group(2) else 0
                if mt.group(2) is not None and not 1 <= array_len <= 255:
                    raise DefinitionError("%s field %s: array length %d out of 1..255" % (where, fname, array_len))
                fields.append(Field(fname, mt.group(1), array_len, in_ext, child.get("units") or "",
                                    child.get("enum") or "", clean(child.text)))
        if not fields:
            raise DefinitionError("%s: no fields" % where)
        msg = Message(msgid, name, clean(m.findtext("description")), fields)
        if msg.max_len > 255:
            raise DefinitionError("%s: payload of %d bytes exceeds 255" % (where, msg.max_len))
        messages.append(msg)
    if not messages:
        raise DefinitionError("%s: no <message> elements" % path)
    return messages


def cpp_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def emit_message(msg):
    o = []
    ident = msg.struct_name
    o.append("// %s (id %d): %s" % (msg.name, msg.msgid, msg.description))
    o.append("struct %s {" % ident)
    o.append("  static constexpr std::uint32_t kId = %d;" % msg.msgid)
    o.append("  static constexpr const char* kName = %s;" % cpp_string(msg.name))
    o.append("  static constexpr std::uint8_t kCrcExtra = %d;" % msg.crc_extra)
    o.append("  static constexpr std::size_t kMinLen = %d;  // MAVLink 1 length, no extensions" % msg.min_len)
    o.append("  static constexpr std::size_t kMaxLen = %d;" % msg.max_len)
    o.append("  static constexpr int kTargetSystemOffset = %d;  // -1 = none" % msg.target_system_offset)
    o.append("  static constexpr int kTargetComponentOffset = %d;" % msg.target_component_offset)
    o.append("  static constexpr std::size_t kFieldCount = %d;" % len(msg.fields))
    o.append("")
    for f in msg.fields:
        init = " = 3" if f.base_type == "uint8_t_mavlink_version" else "{}"
        notes = []
        if f.units:
            notes.append("[%s]" % f.units)
        if f.enum:
            notes.append("%s:" % f.enum)
        if f.description:
            notes.append(f.description)
        if f.extension:
            notes.append("(extension)")
        o.append("  %s %s%s;  // %s" % (f.cpp_type(), f.name, init, " ".join(notes)))
    o.append("")
    # field metadata in XML order, parallel to the members
    o.append("  static constexpr std::array<FieldInfo, kFieldCount> kFields{{")
    for f in msg.fields:
        o.append("      {%s, %s, %s, %d, %d, %d, %s}," % (
            cpp_string(f.name), cpp_string(f.type_text()), cpp_string(f.units), f.offset,
            f.element_size, f.array_len, "true" if f.extension else "false"))
    o.append("  }};")
    o.append("")
    o.append("  // writes kMaxLen bytes in wire order (untruncated); returns kMaxLen")
    o.append("  std::size_t encode(std::uint8_t* out) const {")
    for f in msg.wire_fields:
        if f.array_len and f.element_size == 1:
            o.append("    wire::put_bytes(out + %d, %s);" % (f.offset, f.name))
        elif f.array_len:
            o.append("    for (std::size_t i = 0; i < %d; ++i) wire::put_le(out + %d + i * %d, %s[i]);" % (
                f.array_len, f.offset, f.element_size, f.name))
        else:
            o.append("    wire::put_le(out + %d, %s);" % (f.offset, f.name))
    o.append("    return kMaxLen;")
    o.append("  }")
    o.append("")
    o.append("  // reads a payload of any length: bytes past len (truncated or v1) read as zero")
    o.append("  static %s decode(const std::uint8_t* payload, std::size_t len) {" % ident)
    o.append("    std::array<std::uint8_t, kMaxLen> p{};")
    o.append("    if (len > kMaxLen) len = kMaxLen;")
    o.append("    if (len > 0) std::memcpy(p.data(), payload, len);")
    o.append("    %s m;" % ident)
    for f in msg.wire_fields:
        if f.array_len and f.element_size == 1:
            o.append("    wire::get_bytes(p.data() + %d, m.%s);" % (f.offset, f.name))
        elif f.array_len:
            o.append("    for (std::size_t i = 0; i < %d; ++i) m.%s[i] = wire::get_le<%s>(p.data() + %d + i * %d);" % (
                f.array_len, f.name, CPP_TYPES[f.base_type], f.offset, f.element_size))
        else:
            o.append("    m.%s = wire::get_le<%s>(p.data() + %d);" % (f.name, CPP_TYPES[f.base_type], f.offset))
    o.append("    return m;")
    o.append("  }")
    o.append("")
    for qual in ("", " const"):
        o.append("  // calls v(const FieldInfo&, field) for each field in XML order")
        o.append("  template <class V>")
        o.append("  void visit(V&& v)%s {" % qual)
        for i, f in enumerate(msg.fields):
            o.append("    v(kFields[%d], %s);" % (i, f.name))
        o.append("  }")
    o.append("")
    o.append("  friend bool operator==(const %s&, const %s&) = default;" % (ident, ident))
    o.append("};")
    o.append("")
    return o


def generate(messages, source_name):
    o = [
        "#pragma once",
        "// Typed MAVLink messages. GENERATED by tools/mavgen/mavgen.py from",
        "// %s; do not edit, change the XML instead." % source_name,
        "//",
        "// Each struct: kId, kName, kCrcExtra, kMinLen, kMaxLen, target offsets,",
        "// fields in XML order with their C types (arrays as std::array),",
        "// encode(out) -> kMaxLen bytes untruncated (encoder.h truncates),",
        "// decode(payload, len) zero-filling past len, visit(v) over the fields.",
        "// Use mavlink::pack(msg, ...) and mavlink::unpack(frame, msg) from encoder.h.",
        "//",
        "// Thread safety: plain value types.",
        "",
        "#include <array>",
        "#include <cstddef>",
        "#include <cstdint>",
        "#include <cstring>",
        "#include <type_traits>",
        "",
        '#include "mavlink/frame.h"',
        '#include "mavlink/wire.h"',
        "",
        "namespace hilsim::mavlink {",
        "",
        "inline constexpr std::size_t kTypedMessageCount = %d;" % len(messages),
        "",
    ]
    for msg in messages:
        o += emit_message(msg)
    names = ", ".join(m.struct_name for m in messages)
    o.append("// calls f(std::type_identity<T>{}) for every typed message T, in id order")
    o.append("template <class F>")
    o.append("void for_each_message_type(F&& f) {")
    for m in sorted(messages, key=lambda m: m.msgid):
        o.append("  f(std::type_identity<%s>{});" % m.struct_name)
    o.append("}")
    o.append("")
    o.append("// decodes a frame of a typed message and calls f(const T&); false if the msgid is not typed here")
    o.append("template <class F>")
    o.append("bool visit_message(const Frame& frame, F&& f) {")
    o.append("  switch (frame.msgid) {")
    for m in sorted(messages, key=lambda m: m.msgid):
        o.append("    case %s::kId: f(%s::decode(frame.payload(), frame.payload_len)); return true;" % (
            m.struct_name, m.struct_name))
    o.append("    default: return false;")
    o.append("  }")
    o.append("}")
    o.append("")
    o.append("// typed messages: %s" % names)
    o.append("")
    o.append("}  // namespace hilsim::mavlink")
    return "\n".join(o) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--xml", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        messages = load_definitions(args.xml)
    except DefinitionError as e:
        sys.stderr.write("mavgen: error: %s\n" % e)
        return 1
    text = generate(messages, args.xml.replace("\\", "/").split("/src/")[-1])
    with open(args.out, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
