"""phy_tx: MAC frames (PDUs) to GMSK bursts, from stock GNU Radio blocks (docs/radios.md).

PDU → a guard that drops (and counts) anything but a PDU of 1..MAX_FRAME_BYTES bytes, since
a malformed message would end protocol_formatter_async's thread → protocol_formatter_async (access code + length twice, header_format_default) → preamble
before the header and tail after the frame (pdu_lambda) → tagged streams → tagged_stream_mux
→ gmsk_mod → one complex burst PDU per frame on `bursts`, the frame's metadata kept (the MAC
blocks' `radio`, which the channel mixer reads). With stream_output, the bursts also leave as
one stream with tx_sob / tx_eob on each burst's first and last sample (pdu_to_stream_c), as a
USRP sink wants them.
"""

import threading

import numpy as np
import pmt
from gnuradio import blocks, digital, gr, pdu

from . import phy_format as fmt


class pdu_guard(gr.basic_block):
    """Passes PDUs of 1..max_bytes bytes (metadata a dictionary or nil) from `in` to `out`;
    counts and drops every other message (rejected())."""

    def __init__(self, max_bytes):
        gr.basic_block.__init__(self, "ncsmac_pdu_guard", in_sig=None, out_sig=None)
        self.max_bytes = max_bytes
        self._rejected = 0
        self._lock = threading.Lock()
        self.message_port_register_in(pmt.intern("in"))
        self.message_port_register_out(pmt.intern("out"))
        self.set_msg_handler(pmt.intern("in"), self._handle)

    def _handle(self, message):
        if pmt.is_pair(message) and pmt.is_u8vector(pmt.cdr(message)) and \
                1 <= pmt.length(pmt.cdr(message)) <= self.max_bytes:
            meta = pmt.car(message)
            if pmt.is_dict(meta) or pmt.is_null(meta):
                if pmt.is_null(meta):
                    message = pmt.cons(pmt.make_dict(), pmt.cdr(message))
                self.message_port_pub(pmt.intern("out"), message)
                return
        with self._lock:
            self._rejected += 1

    def rejected(self):
        with self._lock:
            return self._rejected


class phy_tx(gr.hier_block2):
    def __init__(self, sample_rate_hz=200e3, samples_per_symbol=4, bt=0.35,
                 stream_output=False):
        fmt.check_rates(sample_rate_hz, samples_per_symbol)
        if not 0 < bt <= 1:
            raise ValueError("bt: %r; allowed: 0 < bt <= 1" % (bt,))
        gr.hier_block2.__init__(
            self, "ncsmac_phy_tx", gr.io_signature(0, 0, 0),
            gr.io_signature(1, 1, gr.sizeof_gr_complex) if stream_output
            else gr.io_signature(0, 0, 0))
        self.sample_rate_hz = sample_rate_hz
        self.samples_per_symbol = samples_per_symbol
        self.message_port_register_hier_in("pdus")
        self.message_port_register_hier_out("bursts")

        preamble = np.frombuffer(fmt.PREAMBLE, np.uint8)
        tail = np.frombuffer(fmt.TAIL, np.uint8)
        self.formatter = digital.protocol_formatter_async(
            digital.header_format_default(fmt.ACCESS_CODE, fmt.ACCESS_CODE_THRESHOLD))
        # Python blocks stay referenced by the hier block (GNU Radio does not hold them).
        self.add_preamble = pdu.pdu_lambda(lambda h: np.concatenate([preamble, h]), "UVEC")
        self.add_tail = pdu.pdu_lambda(lambda p: np.concatenate([p, tail]), "UVEC")
        header_stream = pdu.pdu_to_tagged_stream(gr.types.byte_t, fmt.LENGTH_TAG)
        frame_stream = pdu.pdu_to_tagged_stream(gr.types.byte_t, fmt.LENGTH_TAG)
        mux = blocks.tagged_stream_mux(gr.sizeof_char, fmt.LENGTH_TAG)
        modulator = digital.gmsk_mod(samples_per_symbol, bt)
        # gmsk_mod makes 8 · sps samples of each byte; the length tag still counts bytes.
        scale = blocks.tagged_stream_multiply_length(
            gr.sizeof_gr_complex, fmt.LENGTH_TAG, 8 * samples_per_symbol)
        # tagged_stream_to_pdu needs a whole burst in its input buffer (8191 samples by
        # default: 255 bytes at 4 samples per symbol; a longer burst stalls the transmitter).
        scale.set_min_output_buffer(fmt.burst_samples(fmt.MAX_FRAME_BYTES, samples_per_symbol))
        to_pdu = pdu.tagged_stream_to_pdu(gr.types.complex_t, fmt.LENGTH_TAG)

        self.guard = pdu_guard(fmt.MAX_FRAME_BYTES)
        self.msg_connect(self, "pdus", self.guard, "in")
        self.msg_connect(self.guard, "out", self.formatter, "in")
        self.msg_connect(self.formatter, "header", self.add_preamble, "pdu")
        self.msg_connect(self.formatter, "payload", self.add_tail, "pdu")
        self.msg_connect(self.add_preamble, "pdu", header_stream, "pdus")
        self.msg_connect(self.add_tail, "pdu", frame_stream, "pdus")
        self.connect(header_stream, (mux, 0))
        self.connect(frame_stream, (mux, 1))
        self.connect(mux, modulator, scale, to_pdu)
        self.msg_connect(to_pdu, "pdus", self, "bursts")
        if stream_output:
            self.to_stream = pdu.pdu_to_stream_c(pdu.EARLY_BURST_APPEND, 64)
            self.msg_connect(to_pdu, "pdus", self.to_stream, "pdus")
            self.connect(self.to_stream, self)

    def rejected(self):
        """Messages on `pdus` that were not a PDU of 1..MAX_FRAME_BYTES bytes (dropped)."""
        return self.guard.rejected()

    def post(self, frame, meta=None):
        """Sends one frame (bytes) as if it had arrived on `pdus` (for tests and scripts: a
        hier block's own message port cannot be posted to)."""
        self.guard.to_basic_block()._post(
            pmt.intern("in"),
            pmt.cons(meta if meta is not None else pmt.make_dict(),
                     pmt.init_u8vector(len(frame), list(frame))))
