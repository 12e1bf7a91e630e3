id: ncsmac_pdu_counter
label: ncsmac PDU counter
category: '[ncsmac]'
flags: [ python ]

parameters:
-   id: ports
    label: Input ports (names)
    dtype: raw
    default: '["in"]'

inputs:
-   domain: message
    id: in

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.pdu_counter(${ports})

documentation: |-
    Counts the messages on each input port named in Ports and drops them; count(port) reads a count (phy_rx counts its headers, passed and failed frames with it). The input shown is the default's one port.

file_format: 1
