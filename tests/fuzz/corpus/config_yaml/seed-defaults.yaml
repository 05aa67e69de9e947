# semex configuration: every key, its default and its unit
sim:
  radius_m: 0.25  # robot footprint radius [m] (> 0)
  laser_x_m: 0.1  # laser ahead of the robot centre, inside its disc [m]
  dt_s: 0.1  # simulation and control period [s] (in [0.001, 1])
  move_timeout_s: 240  # a single motion gives up after this [s] (> 0)
  stall_time_s: 8  # blocked this long ends a motion as blocked [s] (> 0)
  seed: 1  # noise seed
  laser:
    beams: 361  # number of beams (in [2, 100000])
    fov_rad: 3.141592654  # field of view centred on the forward axis [rad] (in (0, 6.28319])
    range_min_m: 0.05  # readings below are invalid [m] (>= 0)
    range_max_m: 10  # maximum range; beams without a return read +inf [m] (> 0)
    range_stddev_m: 0.01  # Gaussian range noise [m] (>= 0)
  odometry:
    alpha1: 0.0001  # rotation noise variance per squared rotation (>= 0)
    alpha2: 0.0002  # rotation noise variance per squared translation [rad^2/m^2] (>= 0)
    alpha3: 0.01  # translation noise variance per squared translation (>= 0)
    alpha4: 0.0002  # translation noise variance per squared rotation [m^2/rad^2] (>= 0)
    trans_scale_error: 0.01  # systematic translation scale error (fraction) (in (-1, 1))
    rot_scale_error: -0.002  # systematic rotation scale error (fraction) (in (-1, 1))
  camera:
    width: 320  # image width [px] (in [16, 4096])
    height: 240  # image height [px] (in [16, 4096])
    hfov_rad: 2.0943951  # horizontal field of view [rad] (in (0, 3.14159))
    views: 3  # views per node, evenly spread over the full circle (>= 1)
    localization_views: 9  # extra views per node for localization only (not classified), between the others (>= 0)
    height_m: 1  # optical centre above the floor [m] (> 0)
    max_depth_m: 30  # depth beyond this reads 0 [m] (> 0)
    noise_stddev: 2  # per-pixel sensor noise [grey levels] (>= 0)
    lighting_variation: 0.06  # stddev of the per-image brightness factor (>= 0)
  controller:
    max_speed_mps: 0.5  # top speed [m/s] (> 0)
    max_turn_rate_rps: 1.2  # top turn rate [rad/s] (> 0)
    safety_margin_m: 0.08  # clearance added to the robot radius (negative: aims closer, as the bumper tests do) [m]
    lookahead_m: 1.5  # free space checked along each candidate heading [m] (> 0)
    slow_down_m: 0.8  # speed falls linearly below this much free space [m] (>= 0)
    heading_gain: 2  # turn rate per rad of heading error [1/s] (> 0)
    candidate_step_rad: 0.035  # spacing of candidate headings [rad] (in [0.001, 3.14159])
    goal_tolerance_m: 0.12  # goal reached within this distance [m] (> 0)
    turn_in_place_rad: 1  # turn in place above this heading error [rad] (in [0, 3.14159])
  odometry_drift:
    sigma_m: 0.01  # odometry drift between two poses (1 sigma): position, per stretch [m] (>= 0)
    sigma_per_m: 0.02  # position, per metre driven (>= 0)
    sigma_rad: 0.005  # heading, per stretch [rad] (>= 0)
    sigma_rad_per_m: 0.003  # heading, per metre driven [rad/m] (>= 0)
    sigma_rad_per_rad: 0.005  # heading, per radian turned (>= 0)
    sigma_rad_max: 0  # heading drift between any two poses stays below this (0: unbounded) [rad] (>= 0)
scan_matching:
  enabled: true  # align every scan to the map built so far (off: raw wheel odometry)
  resolution_m: 0.05  # likelihood-field cell size [m] (in [0.005, 1])
  max_distance_m: 0.6  # likelihood-field distance saturates here [m] (> 0)
  huber_m: 0.1  # residuals beyond this weigh less (Huber) [m] (> 0)
  point_sigma_m: 0.05  # matched point residual, 1 sigma [m] (> 0)
  prior_sigma_m: 0.05  # odometry prior, position at no motion [m] (> 0)
  prior_sigma_per_m: 0.05  # odometry prior, position per metre driven (>= 0)
  prior_sigma_rad: 0.02  # odometry prior, heading at no motion [rad] (> 0)
  prior_sigma_rad_per_rad: 0.05  # odometry prior, heading per radian turned (>= 0)
  prior_sigma_rad_per_m: 0.01  # odometry prior, heading per metre driven [rad/m] (>= 0)
  iterations: 15  # Gauss-Newton iterations at most (>= 1)
  point_stride: 2  # use every n-th beam (>= 1)
  min_inlier_fraction: 0.5  # fraction of points near a wall below which the match is refused (in [0, 1])
  max_correction_m: 0.5  # corrections larger than this are refused [m] (>= 0)
  max_correction_rad: 0.2  # heading corrections larger than this are refused [rad] (>= 0)
  point_to_line: true  # residuals along the mapped wall's normal (off: distance to the nearest wall point)
  normal_radius_m: 0.25  # scan neighbours within this give a point's surface normal [m] (> 0)
  max_normal_angle_deg: 45  # a point pairs with a wall only when their normals are within this angle [deg] (in (0, 90])
  oriented_normals: true  # a point pairs only with a wall seen from the same side (normals towards the robot)
  match_every_m: 0.5  # during a motion, a streamed scan is matched after this much travel (0: none) [m] (>= 0)
  match_every_rad: 0.5  # during a motion, a streamed scan is matched after this much turning (0: none) [rad] (>= 0)
  drift:
    sigma_m: 0.005  # odometry drift between two poses (1 sigma): position, per stretch [m] (>= 0)
    sigma_per_m: 0.005  # position, per metre driven (>= 0)
    sigma_rad: 0.001  # heading, per stretch [rad] (>= 0)
    sigma_rad_per_m: 0.0003  # heading, per metre driven [rad/m] (>= 0)
    sigma_rad_per_rad: 0.001  # heading, per radian turned (>= 0)
    sigma_rad_max: 0.03  # heading drift between any two poses stays below this (0: unbounded) [rad] (>= 0)
gaps:
  laser_x_m: 0  # laser ahead of the robot centre [m]
  cluster_break_m: 0.12  # breakpoint distance between neighbouring points at 0 m [m] (> 0)
  cluster_break_per_m: 0.035  # breakpoint growth with range [m/m] (>= 0)
  min_cluster_points: 4  # smaller clusters are noise (>= 2)
  split_threshold_m: 0.04  # split where a point is farther from the line [m] (> 0)
  merge_angle_rad: 0.06  # merge adjacent pieces whose directions differ less [rad] (in [0, 3.14159])
  min_segment_length_m: 0.2  # shorter segments are dropped [m] (>= 0)
  min_segment_points: 4  # segments with fewer points are dropped (>= 2)
  group_angle_rad: 0.1  # slope tolerance for grouping [rad] (in [0, 3.14159])
  group_offset_m: 0.2  # offset tolerance between grouped lines [m] (>= 0)
  min_width_m: 0.6  # narrowest candidate gap [m] (> 0)
  max_width_m: 2  # widest candidate gap [m] (> 0)
  corner_gaps: false  # also openings whose one jamb is a wall across the opening's line (a door at a room's corner)
  corner_max_offset_m: 0.35  # ...that wall ending this near the opening's line [m] (>= 0)
  corner_min_angle_rad: 1.05  # ...at least this far from parallel to it [rad] (in [0, 3.14159])
  visibility_margin_m: 0.3  # r' - r must exceed this at every sample [m] (>= 0)
  visibility_spacing_m: 0.05  # spacing of visibility samples [m] (> 0)
  visibility_end_margin_m: 0.08  # samples this close to the endpoints are skipped [m] (>= 0)
  jamb_depth_m: 0.2  # depth of door jambs behind the wall line, skipped when seen obliquely [m] (>= 0)
  min_checked_width_m: 0.3  # less than this left to check: not visible [m] (>= 0)
  min_depth_behind_m: 1  # some beam through the opening must reach this far behind its line, measured across it; 0 = off [m] (>= 0)
  range_stddev_m: 0.01  # laser range noise for the covariance [m] (>= 0)
  bearing_stddev_rad: 0.002  # laser bearing noise for the covariance [rad] (>= 0)
gap_tracker:
  gate_m: 0.6  # same gap when midpoints are closer [m] (> 0)
  max_width_diff_m: 0.5  # and widths differ less [m] (>= 0)
  min_normal_cos: 0.7  # and gap lines are near parallel (|cos| above) (in [0, 1])
classifier:
  features:
    type: "sift"  # feature type: sift, orb or akaze
    max_features: 600  # at most this many keypoints per image (>= 1)
    sift_contrast: 0.03  # SIFT contrast threshold (> 0)
    akaze_threshold: 0.0008  # AKAZE detector threshold (> 0)
    dense_step: 16  # also describe a grid of points every this many px, for the bag of words (0: none) (>= 0)
  vocabulary:
    words: 1000  # vocabulary size K (>= 2)
    max_training_descriptors: 150000  # k-means runs on at most this many descriptors (>= 1)
    iterations: 12  # k-means (Lloyd) iterations (>= 1)
    seed: 1  # k-means++ seed
    normalization: "l1"  # histogram normalization: l1 or l2
    tf_idf: true  # weight words by inverse document frequency
  kernel: "chi2"  # SVM kernel: chi2, rbf or intersection
  spatial_pyramid: true  # also histogram a grid of image cells
  pyramid_rows: 2  # rows of the spatial pyramid's grid (>= 1)
  pyramid_columns: 3  # columns of the spatial pyramid's grid (>= 1)
  c_grid: [1, 10, 100]  # SVM C values tried by cross-validation (> 0)
  gamma_grid: [0.5, 1, 2]  # kernel gamma values tried, as multiples of 1 / mean kernel distance (> 0)
  cv_folds: 3  # cross-validation folds for the C/gamma search (>= 2)
  class_weights: {}  # per-class multipliers of C (class name: weight) (> 0)
  min_keypoints: 12  # fewer keypoints: hard to classify (HTC) (>= 0)
  htc_class: "HTC"  # class given to featureless images
  seed: 1  # seed of libsvm's shuffles
explore:
  policy: "paper"  # which explorer drives: v2 (one planner of pending work) or the paper's strategies (v2 or paper)
  max_nodes: 400  # node budget of the whole exploration (>= 1)
  max_sim_time_s: 3000  # time budget of the whole exploration [s] (> 0)
  room:
    far_depth_m: 2.5  # a view column deeper than this sees far [m] (> 0)
    explained_radius_m: 3  # a far point within this of a node is explained [m] (> 0)
    saturation_columns: 6  # a node with fewer unexplained far columns is saturated (>= 1)
    step_m: 1.8  # length of a local step [m] (> 0)
    step_to_admissible: true  # a step ending in furniture ends at the farthest point on its way where the robot fits
    node_spacing_m: 1  # a step shorter than this makes no new node [m] (>= 0)
    far_reach_m: 5  # far points taken at most this far along their ray [m] (> 0)
    column_stride: 8  # image columns sampled for far features (>= 1)
    max_nodes_per_construct: 45  # a construct counts as explored after this many nodes (>= 1)
    frontiers: false  # a room with every node saturated: look at the frontiers of the robot's grid left inside it (no node's laser saw them) before verifying its gaps
    frontier_max: 4  # ...at most this many per room (>= 0)
    frontier_min_m: 0.5  # ...a frontier at least this long [m] (>= 0)
    frontier_min_unknown_m2: 0.5  # ...with at least this much never seen space behind it [m^2] (>= 0)
    frontier_max_path_m: 10  # ...at most this far to drive [m] (>= 0)
  corridor:
    node_spacing_m: 2.5  # node spacing along a corridor [m] (> 0)
    scan_spacing_m: 0.6  # a scan for gap identification this often [m] (>= 0.05)
    nearer_end_first: true  # the first leg goes to the end the grid shows nearer (false: the way the robot faces)
    verify_in_passing: true  # measure a door in a side wall up close while driving past it, not after both ends
    passing_lateral_m: 1  # in passing: a door whose stand point is at most this far beside the way [m] (>= 0)
    max_branches: 8  # branches followed after both ends (0: both ends only) (>= 0)
    branch_min_m: 1  # a frontier shorter than this is no branch [m] (>= 0)
    open_floor_fraction: 0.75  # a gap across the way at least this fraction of the corridor's width is open floor (in [0, 1])
    branch_min_width_m: 1.25  # the way into a branch is this wide throughout (a door is not) [m] (>= 0)
  verify:
    distance_m: 1.1  # gap verification image taken this far before the gap [m] (> 0)
    nearest_first: true  # verify a construct's gaps nearest first (from where the robot is), not in the order they were first seen
    corner_gaps_last_resort: true  # when the start construct gives no TR with either strategy, look for openings at corners (gaps.corner_gaps) from then on
    remeasure_max_m: 1.5  # a gap re-measured before a door lies within this of the one expected [m] (> 0)
    remeasure_along_margin_m: 0.5  # ...and along the wall within its half width plus this [m] (>= 0)
    peek_far_side: false  # take the far-side image of every verified TR (loop detection)
    min_passage_depth_m: 0.3  # a peek stopped short of this beyond the opening rejects it; a crossing stopped beyond it is through [m] (>= 0)
    far_side_on_demand: true  # a loop candidate TR with no far-side image: go through it, turn round and compare that view with its verification image
  cross:
    distance_m: 1  # drive this far beyond the TR [m] (> 0)
    by_estimate: true  # a door the laser does not see again from its approach point is crossed by its (odometry-frame) estimate
    nearest_by_path: true  # the next TR to cross is the nearest by planned path (false: by straight line)
    by_tour: true  # the next TR to cross is the first of a short tour over every unvisited verified TR (false: the nearest)
    reenter_radius_m: 2  # beyond a TR, a node of an explored construct this near means back in it [m] (>= 0)
  resume:
    enabled: true  # every TR visited but a frontier of the robot's grid reachable without crossing a gap: explore on from there
    min_frontier_m: 1  # ...a frontier at least this long [m] (>= 0)
    min_unknown_m2: 6  # ...with at least this much never seen space behind it (not a pocket behind furniture) [m^2] (>= 0)
    min_node_distance_m: 3  # ...and no node this near it (the topological exploration counts that as explored) [m] (>= 0)
    node_must_have_seen: false  # ...where a node counts only if its laser had the frontier in view (false: any node that near)
    max_resumes: 12  # ...at most this many times in a run (>= 0)
  loops:
    gate_low: 0.002001000667  # gate1: NIS must exceed this for a loop check (>= 0)
    gate_high: 9.210340372  # gate2: NIS must stay below this for a loop check (> 0)
    similarity: 0.12  # image similarity that confirms a loop (in [0, 1])
    pooled_views: true  # loop check: every classified view of the two looks against its counterpart, matches pooled (off: the door-facing views only)
    tr_sigma_m: 0.05  # door midpoint measurement noise [m] (> 0)
    tr_sigma_rad: 0.03  # door orientation measurement noise [rad] (> 0)
    tr_gate_m: 1  # a gap this close to a TR of the same construct is that TR [m] (>= 0)
    tr_max_normal_angle_rad: 1.05  # a gap is a mapped TR only if seen through in the same direction, within this [rad] (in [0, 3.14159])
    corridor_wall_offset_m: 0.5  # corridors: a gap this near a TR's wall line is on its wall, for association by side and order [m] (>= 0)
    max_wall_depth_m: 0.8  # a door's two sides are seen on the wall's two faces, up to this far apart along its normal [m] (>= 0)
    matching:
      ratio: 0.8  # Lowe ratio test threshold (in (0, 1])
      mutual: true  # require mutual best matches
      geometric_check: true  # keep only RANSAC fundamental-matrix inliers
      ransac_threshold_px: 3  # epipolar inlier distance [px] (> 0)
      min_matches_for_geometry: 8  # fewer matches than this: no match at all (>= 0)
      ransac_iterations: 1000  # at most this many RANSAC iterations (>= 1)
      geometric_method: "ransac"  # fundamental-matrix estimator: ransac or usac_fast
      seed: 7  # RANSAC seed
  graph:
    tr_sightings: true  # every laser sighting of a TR from a node joins the pose graph
    crossing_observation: true  # after a crossing, the first node beyond the TR observes it as the robot saw it turned back
    reported_drift: true  # odometry edges add the drift the robot reports (scan matcher: along corridors) to the drift model
    sighting_max_range_m: 6  # sightings farther than this stay out of the graph [m] (>= 0)
    sighting_max_angle_rad: 1.13  # sightings more oblique than this stay out of the graph [rad] (in [0, 3.14159])
    sighting_max_yaw_diff_rad: 0.15  # sightings whose wall line is turned more than this from the TR's stay out of the graph [rad] (in [0, 3.14159])
    far_side_depth_unknown_loose: true  # a far-side TR observation before the wall's thickness is measured: its position along the normal held only loosely
    far_side_unknown_depth_sigma_m: 10  # ...its sigma along the normal (the far face lies 0 to loops.max_wall_depth_m beyond the near one) [m] (> 0)
    depth_window_s: 60  # a TR crossed without its wall's thickness re-measured: a node's scan from its far side this soon after measures it [s] (>= 0)
    optimizer:
      method: "gn"  # gn, lm or relaxation
      max_iterations: 100  # Gauss-Newton / LM iterations at most (>= 0)
      relative_tolerance: 1e-06  # stop when chi2 improves by less than this fraction (>= 0)
      absolute_tolerance: 1e-12  # or when chi2 falls below this (>= 0)
      relaxation_tolerance_m: 0.0001  # relaxation: stop when no position moves more [m] (>= 0)
      relaxation_max_sweeps: 5000  # relaxation: sweeps at most (>= 0)
      relaxation_omega: 1.6  # relaxation: over-relaxation factor in (0, 2) (in (0, 2))
      robust_kernel: "none"  # gn/lm: none, huber or cauchy (IRLS)
      robust_delta: 3  # gn/lm: robust kernel width in sqrt(chi2) units (> 0)
frontier:
  potential_scale: 3  # cost per metre to the frontier (>= 0)
  gain_scale: 1  # cost bonus per metre of frontier size (>= 0)
  min_frontier_size_m: 1  # smaller frontiers are ignored [m] (>= 0)
  blacklist_radius_m: 0.5  # frontiers this close to a blacklisted goal are skipped [m] (>= 0)
  progress_timeout_s: 30  # no progress towards a goal for this long blacklists it [s] (> 0)
  replan_distance_m: 1  # drive at most this far before re-reading the map [m] (> 0)
  robot_margin_m: 0.12  # planner clearance beyond the robot radius [m] (>= 0)
  plan_through_unknown: true  # unknown cells are free for the planner
  max_sim_time_s: 3000  # time budget [s] (> 0)
  max_goals: 2000  # goal budget (>= 1)
  mapper:
    resolution: 0.05  # cell size [m] (in [0.005, 1])
    log_odds_hit: 0.85  # log-odds added where a beam ends (> 0)
    log_odds_miss: -0.4  # log-odds added along a beam (< 0)
    log_odds_min: -4  # lower clamp
    log_odds_max: 4  # upper clamp
    free_below: -0.5  # log-odds below this is free
    occupied_above: 0.6  # log-odds above this is occupied
    no_return_range_m: 0  # beams without a return clear this far, 0 = range_max [m] (>= 0)
localize:
  retrieval: "tree"  # words the index retrieves by: tree (trained on the map's images at load) or classifier
  vocabulary_tree:
    branching: 10  # centres per node of the vocabulary tree (>= 2)
    depth: 5  # levels of the vocabulary tree (up to branching^depth words) (in [1, 8])
    iterations: 8  # k-means (Lloyd) iterations per node (>= 1)
    max_training_descriptors: 100000  # the tree is trained on at most this many descriptors (>= 1)
    seed: 1  # k-means++ seed
  candidates: 16  # images the index pre-selects for verification (>= 1)
  min_matches: 12  # matches the nearest image needs (>= 0)
  expand_around: 3  # the map views around this many best-matching images are verified too (>= 0)
  expand_radius_m: 3  # ...those this close to such an image's camera [m] (>= 0)
  expand_angle_rad: 1.2  # ...when they face within this of it [rad] (in [0, 3.14159])
  max_expanded: 6  # at most this many such views around each (>= 0)
  max_views: 6  # verified map images of one place whose 3D points the query may use (>= 1)
  max_places: 3  # places (a verified view and the verified views near it) solved on their own (>= 1)
  min_view_matches: 10  # matches a view after the nearest needs to be used (>= 0)
  max_neighbours: 10  # adjacent node images each view is triangulated with (>= 0)
  min_parallax_rad: 0.02  # a 3D point's rays must meet at least at this angle [rad] (in [0, 3.14159])
  min_baseline_m: 0.3  # a neighbour closer than this gives no depth [m] (>= 0)
  max_neighbour_distance_m: 4  # neighbours farther than this are not used [m] (>= 0)
  max_view_angle_rad: 1.2  # neighbour views face within this of each other [rad] (in [0, 3.14159])
  epipolar_tolerance_px: 3  # map-view matches lie this close to the map poses' epipolar line [px] (> 0)
  guided_ratio: 0.85  # ratio test among the candidates on the epipolar line (in (0, 1])
  max_triangulation_error_px: 2  # reprojection error of a kept 3D point [px] (> 0)
  laser_depth: true  # keypoints without a triangulated point take their depth from the laser walls or the floor
  laser_max_depth_m: 8  # ...up to this depth [m] (> 0)
  laser_confirm_px: 5  # ...when an adjacent view has a matching keypoint this close to the projection [px] (> 0)
  laser_confirm_ratio: 0.9  # ...passing this ratio test against its neighbours (in (0, 1])
  laser_confirm_distance: 2.5  # ...and at most this times the median epipolar match distance (> 0)
  min_ransac_inliers: 6  # RANSAC inliers a first hypothesis needs (>= 1)
  guided_radius_px: 6  # guided matching looks this far from a map point's projection [px] (> 0)
  guided_view_radius_m: 4  # ...at the points of map views this close to the hypothesis [m] (>= 0)
  projection_ratio: 0.9  # ratio test among the query keypoints near a projection (in (0, 1])
  min_inliers: 12  # inliers of the final pose needed to call it localized (>= 1)
  min_verified_inliers: 10  # ...and inliers among the correspondences from whole-image matching (>= 0)
  pooled_support: true  # ...counted over every place's whole-image matches, once per query keypoint (false: the place's own)
  ransac_reprojection_px: 4  # PnP RANSAC inlier threshold [px] (> 0)
  ransac_iterations: 1000  # PnP RANSAC iterations (>= 1)
  ransac_solver: "planar2"  # PnP RANSAC minimal solver: planar2 (two points, level camera) or ap3p (OpenCV, 6-DoF)
  max_height_error_m: 0.3  # solved camera height must be this close [m] (>= 0)
  max_tilt_rad: 0.12  # solved camera must be this close to level [rad] (>= 0)
  max_offset_from_nearest_m: 6  # solved camera must be this close to the nearest image's [m] (>= 0)
  max_turn_from_nearest_rad: 1.7  # solved camera must face within this of the nearest image's [rad] (>= 0)
  ambiguity_ratio: 0.4  # not localized when a second pose far away has this share of the support (0: no check) (in [0, 1])
  ambiguity_distance_m: 1  # ...and lies farther than this from the first [m] (>= 0)
  ambiguity_iterations: 300  # RANSAC iterations for the second pose (>= 1)
  covariance_scale: 50  # widens the reprojection part of the reported covariance (> 0)
  seed: 11  # RANSAC seed
  features:
    type: "sift"  # feature type: sift, orb or akaze
    max_features: 2000  # at most this many keypoints per image (>= 1)
    sift_contrast: 0.003  # SIFT contrast threshold (> 0)
    akaze_threshold: 0.0008  # AKAZE detector threshold (> 0)
    dense_step: 0  # also describe a grid of points every this many px, for the bag of words (0: none) (>= 0)
  matching:
    ratio: 0.8  # Lowe ratio test threshold (in (0, 1])
    mutual: false  # require mutual best matches
    geometric_check: true  # keep only RANSAC fundamental-matrix inliers
    ransac_threshold_px: 3  # epipolar inlier distance [px] (> 0)
    min_matches_for_geometry: 8  # fewer matches than this: no match at all (>= 0)
    ransac_iterations: 1000  # at most this many RANSAC iterations (>= 1)
    geometric_method: "usac_fast"  # fundamental-matrix estimator: ransac or usac_fast
    seed: 7  # RANSAC seed
limits:
  max_grid_cells: 25000000  # cells of a world's grid (about 30 B each while exploring) (>= 1)
  max_world_side_m: 2000  # widest side of a world's bounding box [m] (> 0)
  max_coordinate_m: 1000000  # largest |coordinate| in a world or map file [m] (> 0)
  max_image_pixels: 25000000  # pixels of an image read, checked from its header (>= 1)
  max_beams: 100000  # beams (and remissions) of one laser scan in a log (>= 2)
  max_line_kb: 1024  # one line of a text file [kB] (> 0)
  max_document_mb: 64  # a file parsed whole: map.json, HouseExpo JSON, g2o [MB] (> 0)
  max_yaml_kb: 4096  # a YAML file: worlds, map_server YAML, configs [kB] (> 0)
  max_log_mb: 2048  # a log read line by line: CARMEN (uncompressed), scan logs [MB] (> 0)
  max_image_memory_mb: 1500  # images an exploration keeps: camera pixels x 3 B x views x node budget [MB] (> 0)
