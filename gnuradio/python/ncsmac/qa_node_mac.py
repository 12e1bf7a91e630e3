#!/usr/bin/env python3
"""QA of node_mac: a poll PDU makes the loop's sample go out as a data frame; bad parameters
are refused naming the parameter; malformed messages on every input are counted, never fatal.
"""

import os
import socket
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pmt  # noqa: E402
from gnuradio import blocks, gr, network  # noqa: E402
from gnuradio import ncsmac  # noqa: E402

import qa_support as qa  # noqa: E402


class NodeMacTest(unittest.TestCase):
    def setUp(self):
        self.tb = gr.top_block()
        self.node = ncsmac.node_mac("pmef", "", 3, 2)
        self.sink = blocks.message_debug()
        self.tb.msg_connect((self.node, "phy_out"), (self.sink, "store"))
        self.tb.start()

    def tearDown(self):
        self.tb.stop()
        self.tb.wait()

    def post(self, port, message):
        self.node.to_basic_block()._post(pmt.intern(port), message)

    def test_a_poll_sends_the_latest_sample(self):
        self.post("app_in", qa.pdu(qa.app_message(qa.SAMPLE, 2, 0, 41, [1.0, 2.0])))
        self.post("app_in", qa.pdu(qa.app_message(qa.SAMPLE, 2, 1, 42, [3.0, -4.5])))
        # Ports have queues of their own, handled in no promised order: poll once the samples
        # are in.
        self.assertTrue(qa.wait_until(lambda: qa.stats(self.node)["app_received"] == 2, 2.0))
        self.post("phy_in", qa.pdu(qa.poll_frame(2)))
        self.assertTrue(qa.wait_until(lambda: self.sink.num_messages() == 1, 2.0))
        message = self.sink.get_message(0)
        self.assertEqual(pmt.to_python(pmt.dict_ref(pmt.car(message), pmt.intern("radio"),
                                                    pmt.PMT_NIL)), 2)
        frame = qa.pdu_data(message)
        self.assertEqual(qa.frame_type(frame), 3)  # data
        self.assertEqual(qa.crc16_kermit(frame), 0)  # a valid CRC-16/KERMIT trailer
        # Data payload at offset 10: loop u16, update_sequence u32, step i64, n u8, f64 × n.
        self.assertEqual(int.from_bytes(frame[16:24], "little", signed=True), 42)
        s = qa.stats(self.node)
        self.assertEqual(s["app_received"], 2)
        self.assertEqual(s["mac_data_frames_sent"], 1)

    def test_malformed_messages_on_every_input_are_counted(self):
        bad = [pmt.intern("not a pdu"), pmt.cons(pmt.PMT_NIL, pmt.init_f32vector(2, [1, 2])),
               pmt.cons(pmt.from_long(3), pmt.init_u8vector(1, [1]))]
        for port in ("app_in", "phy_in"):
            for message in bad:
                self.post(port, message)
            self.post(port, qa.pdu(b""))
            self.post(port, qa.pdu(bytes(range(200))))
        corrupted = bytearray(qa.poll_frame(2))
        corrupted[3] ^= 0x10
        self.post("phy_in", qa.pdu(bytes(corrupted)))
        self.post("app_in", qa.pdu(qa.app_message(qa.SAMPLE, 1, 0, 1, [1.0])))  # loop 1's

        def counted():
            s = qa.stats(self.node)
            return s["not_pdus"] == 6 and s["app_rejected"] == 3 and s["phy_rejected"] == 3

        self.assertTrue(qa.wait_until(counted, 2.0), qa.stats(self.node))
        s = qa.stats(self.node)
        self.assertEqual(s["phy_rejected_bad_crc"], 1)
        self.assertEqual(s["mac_updates_received"], 0)
        # Still working: a sample and a poll give a data frame.
        self.post("app_in", qa.pdu(qa.app_message(qa.SAMPLE, 2, 0, 5, [1.0])))
        self.assertTrue(qa.wait_until(lambda: qa.stats(self.node)["app_received"] == 1, 2.0))
        self.post("phy_in", qa.pdu(qa.poll_frame(2)))
        self.assertTrue(qa.wait_until(lambda: self.sink.num_messages() == 1, 2.0))

    def test_stats_come_out_on_the_port_at_stop(self):
        tb = gr.top_block()
        node = ncsmac.node_mac("slotted_aloha", "", 4, 1, stats_period_s=0.05)
        sink = blocks.message_debug()
        tb.msg_connect((node, "stats"), (sink, "store"))
        tb.start()
        self.assertTrue(qa.wait_until(lambda: sink.num_messages() >= 2, 2.0))
        tb.stop()
        tb.wait()
        last = pmt.to_python(sink.get_message(sink.num_messages() - 1))
        self.assertIn("mac_data_frames_sent", last)
        self.assertIn("timer_lateness_p99_us", last)


class NodeMacOverUdpTest(unittest.TestCase):
    def test_a_plant_attaches_by_udp_through_socket_pdu(self):
        # The testbed's plants send their samples to the radio's UDP port: a socket_pdu
        # server in front of app_in takes them unchanged.
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
            probe.bind(("127.0.0.1", 0))
            port = probe.getsockname()[1]
        tb = gr.top_block()
        server = network.socket_pdu("UDP_SERVER", "127.0.0.1", str(port), 1500)
        node = ncsmac.node_mac("pmef", "", 3, 3)
        sink = blocks.message_debug()
        tb.msg_connect((server, "pdus"), (node, "app_in"))
        tb.msg_connect((node, "phy_out"), (sink, "store"))
        tb.start()
        try:
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as plant:
                plant.sendto(qa.app_message(qa.SAMPLE, 3, 0, 77, [9.0]), ("127.0.0.1", port))
            self.assertTrue(qa.wait_until(lambda: qa.stats(node)["app_received"] == 1, 2.0))
            node.to_basic_block()._post(pmt.intern("phy_in"), qa.pdu(qa.poll_frame(3)))
            self.assertTrue(qa.wait_until(lambda: sink.num_messages() == 1, 2.0))
            frame = qa.pdu_data(sink.get_message(0))
            self.assertEqual(int.from_bytes(frame[16:24], "little", signed=True), 77)
        finally:
            tb.stop()
            tb.wait()


class NodeMacParametersTest(unittest.TestCase):
    def test_bad_parameters_name_the_parameter(self):
        cases = [(("csma", "", 3, 1), "protocol: unknown protocol"),
                 (("pmef", "", 3, 4), "loop: 4; allowed: 1..3"),
                 (("pmef", "slot=3", 3, 1), "options: slot=3: unknown key"),
                 (("pmef", "", 0, 1), "loop_count: 0 loops"),
                 (("slotted_aloha", "access_probability=2", 3, 1), "protocol.access_probability")]
        for args, text in cases:
            with self.assertRaises(ValueError) as raised:
                ncsmac.node_mac(*args)
            self.assertIn(text, str(raised.exception))


if __name__ == "__main__":
    unittest.main()
