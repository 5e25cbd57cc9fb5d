# Free sloshing of a rectangular tank (L = 1 m, h = 0.5 m): the issue 4 validation case.
name: rectangle free decay
section: {bottom_width: 1.0, depth: 0.5, slope: 0, freeboard: 0.3}
resolution: {particles_per_depth: 20}
excitation: {type: free_decay, amplitude_m: 0.01, mode: 1}
