# Cluster segmenter (lidar_completion/ClusterSegmenterNodelet, `segmenter_node clusters`).
# Sensor frame, metres. Defaults suit a roof-mounted HDL-64E (1.73 m above the ground).
ground_search_height: -1.0   # only points lower than this can belong to the ground plane
ground_distance: 0.15        # points this close to the RANSAC plane are ground
max_ground_slope_deg: 10.0   # the plane's normal within this angle of +z
ground_iterations: 100       # RANSAC iterations
max_range: 50.0              # ignore points farther than this (xy)
max_height: 1.5              # (with max_height_box) ignore points higher above the ground
cluster_tolerance: 0.5       # Euclidean clustering distance
min_cluster_points: 20
max_cluster_points: 30000
split_levels: 2              # a cluster too large for a vehicle is clustered again in xy at 0.6x the tolerance, this many times; one still too long is cut where its top dips
min_length: 1.5              # keep clusters whose fitted box looks like a vehicle
max_length: 8.0
min_width: 0.5
max_width: 3.5
min_height: 0.4
max_height_box: 3.5
min_vehicle_score: 0.5       # clusters scoring lower are published as class Unknown, the others as Car (core/segmentation.h: VehicleScoreConfig)
vehicle_boxes: true          # a Car's box is its whole-vehicle box (core/vehicle_box.h), grown into the side the sensor (at the cloud frame's origin) cannot see; false: the smallest box around its points
vehicle_box:
  prior_length: 4.4          # a vehicle seen shorter than min_seen_length is grown to this (m)
  prior_width: 1.95          # ... narrower than min_seen_width to this (the training cars' median)
  min_seen_length: 3.6
  min_seen_width: 1.6
  max_end_view_length: 2.4   # a cluster at most this long is seen end-on: its length runs along the line of sight
  min_end_face_width: 1.3    # a short length is grown away from the sensor when this much width is seen, else about its middle
  seen_length_margin: 0.08   # added to a length seen whole (both ends): scans rarely hit the bumpers' extremes
  seen_width_margin: 0.045   # added to a width seen whole, on the side away from the sensor
  heading_band: 0.5          # the heading is fitted to the lowest half of the cluster's height (the body; cabins are inset)
  heading_min_distance: 0.1  # the L-shape closeness criterion's d0 (m): a far car's returns scatter about its outline
  occlusion_aware_length: false  # a short length grown only where the sweep shows the car may continue unseen (docs/results/s35/occlusion_rule.md)
  min_whole_length: 2.2      # ... and kept as seen when both its ends show free space past them and at least this much is seen (m)
  end_probe_distance: 0.5    # each end probed this far past it (m)
  free_space_margin: 0.25    # a probe is seen past with a return this much farther and nothing standing nearer than that (m)
max_points: 500000           # sweeps with more points are rejected as malformed
# Track ids for the Cars (core/box_tracker.h), so that the completion node reports Consistency
# and refreshes MMD per track (docs/RESULTS.md, "The cluster path's tracker").
tracking:
  enabled: true
  boxes: true                # publish the tracker's smoothed box (validation drives: CD-L1 -0.26, called); false: the sweep's own
  frame: ""                  # a frame fixed in the world (odom) to track in, through TF; "": the cloud's frame
  tf_timeout: 0.1            # seconds to wait for that transform; a sweep without one is published untracked
  max_distance: 2.0          # m (xy): a box joins the track whose predicted centre is this close
  max_coast_s: 0.5           # a track unseen this long is forgotten (a car seen again gets a new id)
  position_gain: 0.5         # alpha-beta filter on the centre: share of the offset taken (1: none smoothed)
  velocity_gain: 0.2         # ... and into the velocity
  heading_gain: 0.5          # share of the heading residual (modulo 180 degrees) taken
  size_gain: 0.3             # share of the extents' difference taken
  max_heading_residual_deg: 30  # a box turned farther than this (modulo 180) updates the centre only
  heading_misses: 3          # ... unless this many in a row: then the track takes its heading and extents (its own were wrong)
  max_tracks: 256
