# Sphere bed of the LIGGGHTS cross-check: the quick bed geometry (0.46 x 0.22 x 0.06 m, 2 layers)
# with mono spheres of 15 mm (about 2100 grains). Open loop (each layer deposited and settled once
# at friction 0.3, no packing search) to keep the preparation to a few minutes on 2 shared cores;
# the cross-check needs the same bed in both codes, not a particular packing.
preset: quick
bed: {name: peer-spheres, length_m: 0.46, width_m: 0.22, depth_m: 0.06, layers: 2, target_packing: 0.62,
      tolerance: 0.01, settle_friction: 0.3, min_friction: 0.0, run_friction: 0.8, max_trials: 6,
      closed_loop: false, seed: 1}
grain: {shape: sphere, equivalent_diameter_m: 0.015, distribution: mono}
material: {shear_modulus_Pa: 5.0e7, poisson: 0.3, density_kgm3: 2875, restitution: 0.5, wall_friction: 0.5}
run: {dt_safety: 0.2, rest_energy: 1.0e-4, max_settle_time_s: 0.6}
