id: ncsmac_channel_mixer
label: ncsmac channel mixer
category: '[ncsmac]'
flags: [ python ]

parameters:
-   id: radio_count
    label: Radios (N + 1)
    dtype: int
    default: '5'
-   id: gain_db
    label: Link gains (dB, number or rows [sender][receiver])
    dtype: raw
    default: '0.0'
-   id: delay_samples
    label: Link delays (samples, number or rows)
    dtype: raw
    default: '0'
-   id: noise_amplitude
    label: Noise amplitude (number or one per radio)
    dtype: raw
    default: '0.1'
-   id: seed
    label: Seed
    dtype: int
    default: '1'
-   id: sample_rate_hz
    label: Sample rate (Hz)
    dtype: real
    default: '200000.0'
-   id: realtime
    label: Real time
    dtype: bool
    default: 'True'
    options: ['True', 'False']
    option_labels: ['Yes', 'No']
-   id: flush_samples
    label: Noise around each burst (samples)
    dtype: int
    default: '32'

inputs:
-   domain: message
    id: bursts

outputs:
-   domain: stream
    dtype: complex
    multiplicity: ${ radio_count }

asserts:
- ${ radio_count >= 2 }

templates:
    imports: from gnuradio import ncsmac
    make: ncsmac.channel_mixer(${radio_count}, ${gain_db}, ${delay_samples}, ${noise_amplitude},
        ${seed}, ${sample_rate_hz}, ${realtime}, flush_samples=${flush_samples})

documentation: |-
    The virtual air at sample level: burst PDUs (metadata `radio`: the sender) summed into one output stream per receiver with per-link gain, delay and carrier phase and each receiver's noise; half duplex; each receiver is handed only the samples within flush_samples of a burst that reaches it, so idle transmitters and idle receivers cost nothing (docs/radios.md, "Channel mixer").

file_format: 1
