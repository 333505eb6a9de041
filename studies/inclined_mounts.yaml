kind: modal
title: "Beyond the paper: springs 1-4 inclined 15 degrees towards the centre of mass"
description: >
  The baseline with the axes of springs 1-4 leaning 15 degrees towards the centre of mass
  (pumps/inclined15.yaml; rigidities, positions and mass unchanged): natural frequencies, mode
  shapes and each mode's kinetic-energy shares per DOF (modes.csv, ke_share_*_pct), the measure
  of how far inclining the mounts couples the translations and rotations. Compare with
  baseline_modal; the angle sweep is inclined_mounts_angle, the band inclined_mounts_band.
pump: pumps/inclined15.yaml
