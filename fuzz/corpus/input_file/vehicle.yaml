vehicle: {inertia_kgm2: [0.001, 0.001, 0.5], mass_kg: 2.4, a_max_mps2: 3}
