id: ncsmac_phy_tx
label: ncsmac PHY TX (GMSK)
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
-   id: bt
    label: Gaussian BT
    dtype: real
    default: '0.35'
-   id: stream_output
    label: Stream output (tx_sob/tx_eob)
    dtype: bool
    default: 'False'
    options: ['True', 'False']
    option_labels: ['Yes', 'No']

inputs:
-   domain: message
    id: pdus

outputs:
-   domain: message
    id: bursts
    optional: true
-   domain: stream
    dtype: complex
    hide: ${ not stream_output }
    optional: true

asserts:
- ${ samples_per_symbol >= 2 }
- ${ sample_rate_hz > 0 }

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.phy_tx(${sample_rate_hz}, ${samples_per_symbol}, ${bt}, ${stream_output})

documentation: |-
    MAC frames (PDUs of one wire-format frame) to GMSK bursts: preamble, access code, length twice, the frame, a tail (docs/radios.md, "PHY").
    bursts: one complex PDU per frame, the frame's metadata kept (the channel mixer reads `radio`). With stream output: the bursts as one stream tagged tx_sob/tx_eob for a USRP sink.

file_format: 1
