"""The radio end shared by usrp_node and usrp_gateway: a USRP (B200mini: one TX and one RX
chain, LOs tuned apart) or, for a dry run, a null sink and a null source throttled to the
sample rate (a radio's pace), so the rest of the flowgraph runs unchanged without hardware.
"""

from gnuradio import blocks, gr


def front_end(serial, sample_rate_hz, tx_freq_hz, rx_freq_hz, tx_gain_db, rx_gain_db,
              dry_run):
    """Returns (sink, source): the transmitter takes bursts tagged tx_sob/tx_eob, the
    receiver gives a continuous complex stream."""
    if dry_run:
        sink = blocks.null_sink(gr.sizeof_gr_complex)
        source = blocks.null_source(gr.sizeof_gr_complex)
        throttle = blocks.throttle(gr.sizeof_gr_complex, sample_rate_hz, True)
        return sink, (source, throttle)
    from gnuradio import uhd
    address = "serial=%s" % serial if serial else ""
    # No length tag name: the sink then starts and ends bursts at tx_sob / tx_eob.
    sink = uhd.usrp_sink(address, uhd.stream_args(cpu_format="fc32", channels=[0]), "")
    sink.set_samp_rate(sample_rate_hz)
    sink.set_center_freq(tx_freq_hz, 0)
    sink.set_gain(tx_gain_db, 0)
    sink.set_antenna("TX/RX", 0)
    source = uhd.usrp_source(address, uhd.stream_args(cpu_format="fc32", channels=[0]))
    source.set_samp_rate(sample_rate_hz)
    source.set_center_freq(rx_freq_hz, 0)
    source.set_gain(rx_gain_db, 0)
    source.set_antenna("RX2", 0)
    return sink, (source,)


def connect_front_end(tb, tx, rx, front):
    """tx (phy_tx with stream output) into the sink, the source chain into rx (phy_rx)."""
    sink, source_chain = front
    tb.connect(tx, sink)
    tb.connect(*source_chain, rx)
