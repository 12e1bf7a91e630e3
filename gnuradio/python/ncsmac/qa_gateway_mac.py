#!/usr/bin/env python3
"""QA of gateway_mac: its first beacon at the start, a node's data frame forwarded as an update
datagram for that loop's controller, forged and malformed PDUs counted, bad parameters named.
"""

import os
import struct
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pmt  # noqa: E402
from gnuradio import blocks, gr  # noqa: E402
from gnuradio import ncsmac  # noqa: E402

import qa_support as qa  # noqa: E402


def data_frame(loop, source, step, values):
    payload = struct.pack("<HIqB", loop, 0, step, len(values)) + \
        struct.pack("<%dd" % len(values), *values)
    return qa.wire_frame(3, 0, source, 0, payload)


class GatewayMacTest(unittest.TestCase):
    def setUp(self):
        self.tb = gr.top_block()
        self.gateway = ncsmac.gateway_mac("round_robin", "", 4, [])
        self.phy = blocks.message_debug()
        self.app = blocks.message_debug()
        self.tb.msg_connect((self.gateway, "phy_out"), (self.phy, "store"))
        self.tb.msg_connect((self.gateway, "app_out"), (self.app, "store"))
        self.tb.start()

    def tearDown(self):
        self.tb.stop()
        self.tb.wait()

    def post(self, message):
        self.gateway.to_basic_block()._post(pmt.intern("phy_in"), message)

    def test_beacon_at_start_and_updates_to_the_controllers(self):
        self.assertTrue(qa.wait_until(lambda: self.phy.num_messages() >= 1, 2.0))
        beacon = qa.pdu_data(self.phy.get_message(0))
        self.assertEqual(qa.frame_type(beacon), 1)
        self.assertEqual(qa.crc16_kermit(beacon), 0)
        self.post(qa.pdu(data_frame(3, 3, 17, [0.25, -8.0])))
        self.assertTrue(qa.wait_until(lambda: self.app.num_messages() == 1, 2.0))
        message = self.app.get_message(0)
        self.assertEqual(pmt.to_python(pmt.dict_ref(pmt.car(message), pmt.intern("loop"),
                                                    pmt.PMT_NIL)), 3)
        update = qa.parse_app_message(qa.pdu_data(message))
        self.assertEqual((update["type"], update["loop"], update["sequence"], update["step"]),
                         (qa.UPDATE, 3, 0, 17))
        self.assertEqual(update["values"], (0.25, -8.0))

    def test_forged_and_malformed_pdus_are_counted_not_delivered(self):
        self.assertTrue(qa.wait_until(lambda: self.phy.num_messages() >= 1, 2.0))
        self.post(qa.pdu(data_frame(2, 3, 1, [1.0])))  # node 3 speaking for loop 2
        self.post(qa.pdu(data_frame(7, 7, 1, [1.0])))  # beyond N = 4
        self.post(qa.pdu(data_frame(1, 1, 1, [1.0])[:-1]))  # truncated
        self.post(pmt.from_double(1.5))
        self.post(qa.pdu(bytes(300)))

        def counted():
            s = qa.stats(self.gateway)
            return s["mac_frames_rejected"] == 2 and s["phy_rejected"] == 2 and s["not_pdus"] == 1

        self.assertTrue(qa.wait_until(counted, 2.0), qa.stats(self.gateway))
        self.assertEqual(self.app.num_messages(), 0)


class GatewayMacParametersTest(unittest.TestCase):
    def test_bad_parameters_name_the_parameter(self):
        with self.assertRaises(ValueError) as raised:
            ncsmac.gateway_mac("pmef", "", 2, [])
        self.assertIn("loop_classes", str(raised.exception))
        with self.assertRaises(ValueError) as raised:
            ncsmac.gateway_mac("pmef", "", 2, ["easy", "medium"])
        self.assertIn("loop_classes: loop 2", str(raised.exception))
        ncsmac.gateway_mac("pmef", "", 2, ["easy", "hard"])


if __name__ == "__main__":
    unittest.main()
