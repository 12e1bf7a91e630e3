#!/usr/bin/env python3
"""The GRC definitions (grc/*.block.yml) agree with the blocks: the make template, filled
with every parameter's default as GNU Radio Companion would, builds the block, and the
message ports the YAML declares are the block's own."""

import os
import re
import unittest

import pmt
import yaml
from gnuradio import ncsmac

GRC_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "grc")


def filled_make(definition):
    values = {}
    for parameter in definition["parameters"]:
        default = str(parameter["default"])
        values[parameter["id"]] = repr(default) if parameter["dtype"] == "string" else default
    make = definition["templates"]["make"]
    return re.sub(r"\$\{\s*(\w+)\s*\}", lambda m: values[m.group(1)], make)


class GrcBlocksTest(unittest.TestCase):
    def test_every_block_yml_builds_its_block_with_its_ports(self):
        files = sorted(f for f in os.listdir(GRC_DIR) if f.endswith(".block.yml"))
        self.assertEqual(files, ["ncsmac_gateway_mac.block.yml", "ncsmac_node_mac.block.yml"])
        for name in files:
            with open(os.path.join(GRC_DIR, name), encoding="utf-8") as f:
                definition = yaml.safe_load(f)
            self.assertEqual(definition["templates"]["imports"], "from gnuradio import ncsmac")
            block = eval(filled_make(definition), {"ncsmac": ncsmac})  # noqa: S307 (our YAML)
            declared_in = {p["id"] for p in definition.get("inputs", [])}
            declared_out = {p["id"] for p in definition.get("outputs", [])}
            actual_in = set(pmt.to_python(block.to_basic_block().message_ports_in()))
            actual_out = set(pmt.to_python(block.to_basic_block().message_ports_out()))
            self.assertEqual(declared_in, actual_in - {"system"}, name)
            self.assertEqual(declared_out, actual_out, name)


if __name__ == "__main__":
    unittest.main()
