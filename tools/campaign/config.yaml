# The full campaign (issue "Reproduce the paper"): 6 Ad x 7 mu_f x 3 seeds = 126
# packings of N = 1000 by the paper's deposition protocol. Keys are described in
# tools/campaign/README.md; dem-pack options not listed here are dem-pack's defaults.
ad: [0.05, 0.96, 2.4, 8, 16, 48]       # the paper names 0.96, 8, 48; 0.05 stands for Ad -> 0
mu-f: [1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2, 0.1, 1, 10]
seed: [1, 2, 3]
n: 1000
dem-pack:                    # extra dem-pack options, key = option name without dashes
  dt-rayleigh: 0.1           # the fixed step the campaign began with (dem-pack's default is now
                             # the time-step rule; one step for all 126 packings)
checkpoint-every: 500000     # steps between checkpoints (a killed packing loses at most this)
bulk: 4                      # voro-analyze --bulk: mean radii excluded at the floor and the top
results: sample_data/campaign   # committed: tables, summaries, fits, figures, REPORT.md
work: out/campaign           # not committed: packings, checkpoints, logs
bin: build/bin
nice: 10                     # the packings run at this niceness
runtime-minutes: 240         # per packing, for cluster schedulers (resources.runtime)
keep-snapshots: corners      # seed 1 of the four corners of the grid; or a list of [ad, mu_f, seed]
keep-max-bytes: 1000000      # a kept snapshot above this size is an error
