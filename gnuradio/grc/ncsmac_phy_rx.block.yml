id: ncsmac_phy_rx
label: ncsmac PHY RX (GMSK)
category: '[ncsmac]'
flags: [ python ]

parameters:
-   id: sample_rate_hz
    label: Sample rate (Hz)
    dtype: real
    default: '200000.0'
-   id: samples_per_symbol
    label: Samples per symbol
    dtype: int
    default: '4'

inputs:
-   domain: stream
    dtype: complex

outputs:
-   domain: message
    id: pdus
    optional: true
-   domain: message
    id: failed
    optional: true

asserts:
- ${ samples_per_symbol >= 2 }
- ${ sample_rate_hz > 0 }

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.phy_rx(${sample_rate_hz}, ${samples_per_symbol})

documentation: |-
    Complex samples to MAC frames: channel filter, GMSK demodulation, access-code correlation, length header, CRC-16/KERMIT check (docs/radios.md, "PHY").
    pdus: frames whose CRC holds, CRC included. failed: the others (also counted).

file_format: 1
