"""The PHY's framing on the air (docs/radios.md, "PHY"): what phy_tx puts around a MAC frame
and what phy_rx looks for, with the airtime that follows from it.

A burst is, in bits sent MSB first and one GMSK symbol per bit:

    preamble (4 × 0x55) | access code (64 bits) | length (u16) | length (u16) | frame | tail (2 × 0x55)

The frame is one wire-format frame (docs/wire-format.md), CRC-16/KERMIT included. The
preamble gives the receiver's symbol clock recovery alternating bits to lock onto before the
access code; the tail lets the Gaussian pulse of the frame's last bits leave the modulator's
filter (an FIR holds its last taps until more input arrives).
"""

from gnuradio import digital

# GNU Radio's default 64-bit access code (digital.packet_utils), also the header format's.
ACCESS_CODE = digital.packet_utils.default_access_code
PREAMBLE = bytes([0x55] * 4)
TAIL = bytes([0x55] * 2)
# header_format_default: the access code, then the length twice as big-endian u16.
HEADER_BYTES = len(ACCESS_CODE) // 8 + 4
OVERHEAD_BYTES = len(PREAMBLE) + HEADER_BYTES + len(TAIL)
# Bits of the access code that may be wrong and still count as found (of 64): a burst that
# reaches the receiver at 10 dB SNR flips none; noise alone matches 64 bits with ≤ 4 errors at
# a given position with probability sum_{k≤4} C(64,k)/2^64 ≈ 4e-14.
ACCESS_CODE_THRESHOLD = 4
LENGTH_TAG = "packet_len"
# correlate_access_code_bb_ts reads 12 bits of the length field: the longest frame it takes.
# The wire format's longest (a 1024-slot beacon) is 2076 bytes.
MAX_FRAME_BYTES = 4095
# The wire format's CRC (CRC-16/KERMIT): polynomial 0x1021, init 0, reflected in and out, no
# final xor, stored little-endian.
CRC_ARGS = dict(num_bits=16, poly=0x1021, initial_value=0, final_xor=0,
                input_reflected=True, result_reflected=True, swap_endianness=True)


def check_rates(sample_rate_hz, samples_per_symbol):
    """Raises ValueError unless the two rates make a PHY gmsk_mod can build."""
    if not isinstance(samples_per_symbol, int) or samples_per_symbol < 2:
        raise ValueError("samples_per_symbol: %r; allowed: an integer >= 2" % (samples_per_symbol,))
    if not sample_rate_hz > 0:
        raise ValueError("sample_rate_hz: %r; allowed: > 0" % (sample_rate_hz,))


def burst_samples(frame_bytes, samples_per_symbol):
    """Samples of the burst that carries a MAC frame of frame_bytes bytes."""
    return 8 * (OVERHEAD_BYTES + frame_bytes) * samples_per_symbol


def airtime_s(frame_bytes, sample_rate_hz, samples_per_symbol):
    """Seconds on the air of the burst that carries a MAC frame of frame_bytes bytes."""
    return burst_samples(frame_bytes, samples_per_symbol) / sample_rate_hz


def preamble_s(sample_rate_hz, samples_per_symbol):
    """Seconds from a burst's start to the end of its header: what the receiver needs before
    it is locked onto the burst (the counterpart of the medium's preamble_ns)."""
    return 8 * (len(PREAMBLE) + HEADER_BYTES) * samples_per_symbol / sample_rate_hz


def flush_samples(samples_per_symbol):
    """Samples of noise the channel mixer hands a receiver before and after each burst (its
    flush_samples): 8 symbols, a margin over the burst's tail, which alone already pushes
    the frame's last bits through phy_rx (measured: frames leave with nothing after them)."""
    return 8 * samples_per_symbol
