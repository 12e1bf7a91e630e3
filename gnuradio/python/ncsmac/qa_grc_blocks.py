#!/usr/bin/env python3
"""The GRC definitions (grc/*.block.yml) agree with the blocks: the make template, filled
with every parameter's default as GNU Radio Companion would, builds the block, and the
message ports the YAML declares are the block's own."""

import os
import re
import unittest

import pmt
import yaml
from gnuradio import gr, ncsmac

GRC_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "grc")


def filled(template, definition):
    """A GRC template with each ${parameter} (or ${ expression }) replaced by the defaults."""
    values = {}
    for parameter in definition["parameters"]:
        default = str(parameter["default"])
        values[parameter["id"]] = repr(default) if parameter["dtype"] == "string" else default
    return re.sub(r"\$\{\s*([^}]*?)\s*\}",
                  lambda m: re.sub(r"\b(\w+)\b", lambda w: values.get(w.group(1), w.group(1)),
                                   m.group(1)), template)


def filled_make(definition):
    return filled(definition["templates"]["make"], definition)


class GrcBlocksTest(unittest.TestCase):
    def test_every_block_yml_builds_its_block_with_its_ports(self):
        files = sorted(f for f in os.listdir(GRC_DIR) if f.endswith(".block.yml"))
        self.assertEqual(files, ["ncsmac_channel_mixer.block.yml", "ncsmac_gateway_mac.block.yml",
                                 "ncsmac_node_mac.block.yml", "ncsmac_pdu_counter.block.yml",
                                 "ncsmac_phy_rx.block.yml",
                                 "ncsmac_phy_tx.block.yml"])
        for name in files:
            with open(os.path.join(GRC_DIR, name), encoding="utf-8") as f:
                definition = yaml.safe_load(f)
            self.assertEqual(definition["templates"]["imports"], "from gnuradio import ncsmac")
            block = eval(filled_make(definition), {"ncsmac": ncsmac})  # noqa: S307 (our YAML)
            ports = {d: [p for p in definition.get(d, [])] for d in ("inputs", "outputs")}
            declared_in = {p["id"] for p in ports["inputs"] if p["domain"] == "message"}
            declared_out = {p["id"] for p in ports["outputs"] if p["domain"] == "message"}
            if isinstance(block, gr.hier_block2):
                # A hier block's message ports are its inner blocks'; it answers for its own.
                for port in declared_in:
                    self.assertTrue(block.message_port_is_hier_in(pmt.intern(port)), name)
                for port in declared_out:
                    self.assertTrue(block.message_port_is_hier_out(pmt.intern(port)), name)
                signatures = (block.input_signature(), block.output_signature())
            else:
                basic = block.to_basic_block()
                actual_in = set(pmt.to_python(basic.message_ports_in()))
                actual_out = set(pmt.to_python(basic.message_ports_out()))
                self.assertEqual(declared_in, actual_in - {"system"}, name)
                self.assertEqual(declared_out, actual_out, name)
                signatures = (basic.input_signature(), basic.output_signature())
            # Stream ports: as many as the block has, a multiplicity counted by its value.
            for direction, signature in zip(("inputs", "outputs"), signatures):
                streams = [p for p in ports[direction] if p["domain"] == "stream"
                           and not ("hide" in p and eval(filled(p["hide"], definition)))]
                count = sum(int(eval(filled(str(p.get("multiplicity", 1)), definition)))
                            for p in streams)
                self.assertEqual(count, max(signature.max_streams(), 0), (name, direction))


if __name__ == "__main__":
    unittest.main()
