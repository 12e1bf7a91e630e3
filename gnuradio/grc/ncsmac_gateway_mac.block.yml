id: ncsmac_gateway_mac
label: ncsmac gateway MAC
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
-   id: loop_classes
    label: Loop classes
    dtype: raw
    default: '["easy"]'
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
    id: phy_in
    optional: true

outputs:
-   domain: message
    id: phy_out
    optional: true
-   domain: message
    id: app_out
    optional: true
-   domain: message
    id: stats
    optional: true

asserts:
- ${ loop_count >= 1 }
- ${ sample_period_ms > 0 }

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.gateway_mac(${protocol}, ${options}, ${loop_count}, ${loop_classes},
        ${sample_period_ms}, ${seed}, ${repetition}, ${epoch_steady_ns}, ${stats_period_s})

documentation: |-
    The gateway MAC machine of any registered protocol (ncsmac protocols); it starts at scenario time 0.
    phy_in: decoded wire-format frames. phy_out: beacons, polls and ACKs, metadata {radio: 0}. app_out: one testbed update PDU per delivered status update, metadata {loop: i}. stats: MacStats, port counters, timer lateness.
    Loop classes: a built-in class (easy, mid, hard, pendulum, pendulum_physical) per loop or one for all; MEF and pMEF rank by their error models. See docs/radios.md.

file_format: 1
