"""Decodes messages with the Python bindings that LCM's own generator made from the unchanged
mbot_lcm_msgs definitions, for mbot_lcm_msgs_test.cpp.

usage: mbot_lcm_reference.py PYTHON_PATH fingerprints          -> "TYPE HEX" per type
       mbot_lcm_reference.py PYTHON_PATH decode < "TYPE HEX" lines
                                                               -> one JSON object per line:
          {"type", "fingerprint", "decoded": true|false, "error", "roundtrip": bytes equal, "value"}
"""
import importlib
import json
import os
import sys


def reference_class(package_dir, name):
    module = importlib.import_module("mbot_lcm_msgs." + name)
    return getattr(module, name)


def to_plain(value):
    """A decoded message as nested dicts and lists (fields by name)."""
    if hasattr(value, "__slots__"):
        return {slot: to_plain(getattr(value, slot)) for slot in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, bytes):
        return value.decode("utf-8")
    return value


def main():
    python_path, mode = sys.argv[1], sys.argv[2]
    sys.path.insert(0, python_path)
    package_dir = os.path.join(python_path, "mbot_lcm_msgs")
    if mode == "fingerprints":
        for file_name in sorted(os.listdir(package_dir)):
            if file_name.endswith(".py") and not file_name.startswith("_"):
                name = file_name[:-3]
                print(name, reference_class(package_dir, name)._get_packed_fingerprint().hex())
        return 0
    if mode != "decode":
        print("unknown mode " + mode, file=sys.stderr)
        return 2
    for line in sys.stdin:
        if not line.strip():
            continue
        name, hex_bytes = line.split()
        data = bytes.fromhex(hex_bytes)
        cls = reference_class(package_dir, name)
        result = {"type": name, "fingerprint": cls._get_packed_fingerprint().hex(), "decoded": False}
        try:
            message = cls.decode(data)
            result["decoded"] = True
            result["roundtrip"] = message.encode() == data
            result["value"] = to_plain(message)
        except Exception as e:  # a fingerprint or layout mismatch: report it, go on
            result["error"] = repr(e)
        print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
