# Free sloshing of a trapezoidal tank with 40-degree walls (L = 1 m, h = 0.5 m).
name: sloping walls 40 deg, free decay
section: {bottom_width: 1.0, depth: 0.5, slope: 40, freeboard: 0.3}
resolution: {particles_per_depth: 10}
excitation: {type: free_decay, amplitude_m: 0.01, mode: 1}
