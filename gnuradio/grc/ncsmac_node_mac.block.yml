id: ncsmac_node_mac
label: ncsmac node MAC
category: '[ncsmac]'
flags: [ python ]

parameters:
-   id: protocol
    label: Protocol
    dtype: string
    default: pmef
-   id: options
    label: Protocol options
    dtype: string
    default: ''
-   id: loop_count
    label: Loops (N)
    dtype: int
    default: '4'
-   id: loop
    label: Loop
    dtype: int
    default: '1'
-   id: sample_period_ms
    label: Sample period (ms)
    dtype: real
    default: '10.0'
-   id: seed
    label: Seed
    dtype: int
    default: '1'
-   id: repetition
    label: Repetition
    dtype: int
    default: '0'
-   id: epoch_steady_ns
    label: Epoch (steady ns, 0 = at start)
    dtype: int
    default: '0'
-   id: stats_period_s
    label: Stats period (s, 0 = at stop)
    dtype: real
    default: '0.0'

inputs:
-   domain: message
    id: app_in
    optional: true
-   domain: message
    id: phy_in
    optional: true

outputs:
-   domain: message
    id: phy_out
    optional: true
-   domain: message
    id: stats
    optional: true

asserts:
- ${ loop_count >= 1 }
- ${ 1 <= loop <= loop_count }
- ${ sample_period_ms > 0 }

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.node_mac(${protocol}, ${options}, ${loop_count}, ${loop}, ${sample_period_ms},
        ${seed}, ${repetition}, ${epoch_steady_ns}, ${stats_period_s})

documentation: |-
    Loop i's node MAC machine of any registered protocol (`ncsmac protocols` lists them: aloha, slotted_aloha, adra, round_robin, mef, wifresh, pmef)
    app_in: the plant's samples (testbed app protocol PDUs). phy_in: decoded wire-format frames. phy_out: frames to send, metadata {radio: loop}. stats: MacStats, port counters, timer lateness.
    Protocol options: the scenario's [protocol] keys as key=value, e.g. "slot_ms=10 poll_timeout_ms=12". See docs/radios.md.

file_format: 1
