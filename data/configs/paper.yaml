# semex explore --config data/configs/paper.yaml
# The paper's exploration as published (docs/exploration.md, "The paper's policy"): its room
# and corridor strategies, every gap verified standing before it, the run over when every TR
# is visited, on a 3000 s clock; the gap detector without the depth check behind openings
# (docs/gaps.md, 6b), which the paper does not have. For reproducing the paper's tables; the
# default (v2) explores real buildings on a shorter path and ends only when nothing reachable
# is left unseen.
gaps:
  min_depth_behind_m: 0
explore:
  policy: paper
  max_sim_time_s: 3000
