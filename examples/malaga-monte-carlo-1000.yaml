# arsim sweep spec: a 1000-case Monte Carlo of missed approaches at Malaga RWY 13.
# Run it with:  arsim sweep examples/malaga-monte-carlo-1000.yaml --out sweep-1000
#
# Each parameter is a constant (90), a list of values that is an axis of the grid
# ([90, 120, 150]), or a distribution sampled at every draw:
#   {uniform: [low, high]}     {normal: [mean, sd], within: [low, high]}
#   {integers: [low, high]}    {choice: [a, b, c], weights: [1, 2, 1]}
# The cases are every grid point times `draws` draws; every case flies the flow twice,
# once with the conventional missed approach and once with ARS.
name: malaga-monte-carlo-1000
procedure: lemg-rwy13     # a bundled procedure, or a procedure file
aircraft: A320
performance:              # the performance model and its options
  model: bada3            # bada3 or openap (open data: no options)
  bada_dir: null          # your BADA 3 directory, relative to this file (null: demo data)
seed: 2026                # the same spec and seed give bit-identical results
draws: 1000               # Monte Carlo draws per grid point
chunk_size: 50            # cases per result file (a rerun skips finished chunks)
t1_s: 240                 # ARS reinjects no closer than T1 behind the aborting aircraft
parameters:
  spacing_s: {choice: [90, 120, 150, 180]}       # spacing Ts between arrivals, s
  aircraft_to_gap: {integers: [2, 6]}            # k, aircraft between it and the gap
  missed_index: {integers: [0, 4]}               # aircraft landing before the one aborting
  mass_kg: {normal: [58000, 3000], within: [50000, 66000]}
  delta_temp_k: {normal: [0, 8], within: [-40, 40]}  # ISA temperature offset, K
  spacing_jitter_s: 20                           # extra entry spacing U(0, 20) s
