# Small harmonic table motion below resonance (period 1.4 x T1), then free decay.
name: rectangle harmonic
section: {bottom_width: 1.0, depth: 0.5, slope: 0, freeboard: 0.3}
resolution: {particles_per_depth: 10}
excitation: {type: harmonic, amplitude_m: 0.002, period_s: 1.65, duration_s: 6.0, tail_s: 6.0}
