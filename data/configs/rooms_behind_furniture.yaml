# semex explore --config data/configs/rooms_behind_furniture.yaml
# The paper's policy (data/configs/paper.yaml) with rooms seen behind their furniture and
# fewer stops at furniture:
#  - gaps whose space behind is under 1 m deep (niches between cabinets against a wall) are
#    no gaps, so the robot does not drive to them to reject them by image (docs/gaps.md, 6b;
#    the default for every policy);
#  - a room whose nodes are all saturated is looked into at the frontiers of the robot's grid
#    no node's laser saw: the floor behind desks the camera looks over (docs/exploration.md,
#    "Behind the furniture"). The default policy (v2) explores every such frontier anyway.
# On the default bench's 44 worlds (seed 1), against the paper's policy: mean coverage 0.954
# -> 0.969, 39 worlds reach 95 % instead of 36, 80 loops instead of 72 (0 false), 31 false gaps
# instead of 105, for 6 % more path; the path to 95 % coverage is about the same (+1 %).
gaps:
  min_depth_behind_m: 1.0
explore:
  policy: paper
  max_sim_time_s: 3000
  room:
    frontiers: true
