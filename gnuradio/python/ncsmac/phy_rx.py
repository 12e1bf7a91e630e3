"""phy_rx: a complex sample stream to MAC frames (PDUs), from stock GNU Radio blocks
(docs/radios.md).

low-pass channel filter (gmsk_demod has none) → gmsk_demod (quadrature demodulation, symbol
clock recovery, slicer) → correlate_access_code_bb_ts (access code, then the length twice)
→ repack to bytes → tagged_stream_to_pdu → crc_check with the wire format's CRC-16/KERMIT.
Frames whose CRC holds leave on `pdus` (the whole frame, CRC included, as the MAC blocks'
phy_in takes it); the others are counted in `crc_failed()` and leave on `failed`; every header found
counts in `headers_found()` (one C++ pdu_counter keeps the three counts).
"""

from gnuradio import blocks, digital, filter, gr, pdu

from . import phy_format as fmt
from .ncsmac_python import pdu_counter


class phy_rx(gr.hier_block2):
    def __init__(self, sample_rate_hz=200e3, samples_per_symbol=4):
        fmt.check_rates(sample_rate_hz, samples_per_symbol)
        gr.hier_block2.__init__(self, "ncsmac_phy_rx",
                                gr.io_signature(1, 1, gr.sizeof_gr_complex),
                                gr.io_signature(0, 0, 0))
        self.message_port_register_hier_out("pdus")
        self.message_port_register_hier_out("failed")
        bit_rate = sample_rate_hz / samples_per_symbol
        # GMSK at BT 0.35 keeps 99 % of its power within ±0.55 · bit rate (one side); the
        # pass band is a little wider so that the filter does not distort the pulses.
        taps = filter.firdes.low_pass(1.0, sample_rate_hz, 0.75 * bit_rate, 0.25 * bit_rate)
        channel_filter = filter.fir_filter_ccf(1, taps)
        demodulator = digital.gmsk_demod(samples_per_symbol)
        correlator = digital.correlate_access_code_bb_ts(
            fmt.ACCESS_CODE, fmt.ACCESS_CODE_THRESHOLD, fmt.LENGTH_TAG)
        to_bytes = blocks.repack_bits_bb(1, 8, fmt.LENGTH_TAG, False, gr.GR_MSB_FIRST)
        to_pdu = pdu.tagged_stream_to_pdu(gr.types.byte_t, fmt.LENGTH_TAG)
        crc = digital.crc_check(discard_crc=False, skip_header_bytes=0, **fmt.CRC_ARGS)
        # One C++ counter for the three (no Python call per frame).
        self.counter = pdu_counter(["found", "passed", "failed"])

        self.connect(self, channel_filter, demodulator, correlator, to_bytes, to_pdu)
        self.msg_connect(to_pdu, "pdus", crc, "in")
        self.msg_connect(to_pdu, "pdus", self.counter, "found")
        self.msg_connect(crc, "ok", self, "pdus")
        self.msg_connect(crc, "fail", self, "failed")
        self.msg_connect(crc, "ok", self.counter, "passed")
        self.msg_connect(crc, "fail", self.counter, "failed")

    def headers_found(self):
        """Access codes found with a valid length header: frames attempted (crc_check drops
        those shorter than the CRC itself without a message, so failed ones may be fewer
        than found − passed)."""
        return self.counter.count("found")

    def frames_passed(self):
        return self.counter.count("passed")

    def crc_failed(self):
        return self.counter.count("failed")
