# amaius settings. Every setting is listed with its default; a key that is absent keeps it.
# Any value can be overridden on the command line with --set SECTION.KEY=VALUE.

log:
  level: info   # trace, debug, info, warn, error, critical or off (--log-level)
  file: ""      # also write the log to this file; "" logs to stderr only (--log-file)

camera:
  profile: tello  # a profile in config/cameras/ (tello, bebop2) or a path to a profile file

video:
  decoder_threads: 1          # libavcodec decoding threads (1..16); 1 adds no frame latency
  drop_corrupt_frames: true   # skip frames the decoder had to conceal after data loss
  error_log_interval_s: 5.0   # at most one decoder error line per interval; the rest are counted

detector:
  model: yolo-fastest-1.1-xl  # NAME looks for NAME.cfg + NAME.weights; or a path to a .cfg (--model)
  model_dir: ""               # first folder searched; then $AMAIUS_MODELS, then the project's models/
  input_width_px: 0           # network input, a multiple of 32; 0 takes the cfg's [net] width
  input_height_px: 0          # 0 takes the cfg's [net] height
  letterbox: true             # scale keeping the aspect ratio and pad; false stretches the frame
  confidence_threshold: 0.25  # minimum objectness x class probability
  nms_iou_threshold: 0.45     # boxes overlapping more than this are suppressed
  nms_per_class: true         # suppress only within a class; false suppresses across classes
  workers: 1                  # detector threads, one network each (1..64)
  threads_per_worker: 1       # OpenCV threads inside each call (a network's forward pass, a resize) (1..64)
  # COCO classes kept as obstacles; [] keeps all 80.
  obstacle_classes: [bench, chair, couch, potted plant, bed, dining table, toilet, tv,
                     refrigerator, oven, sink, suitcase, backpack, bicycle, umbrella, vase]

link:
  flight_control: false  # false: amaius only observes; it never sends takeoff, rc or land

tello:  # DJI / Ryze Tello, UDP SDK 1.3 / 2.0
  address: 192.168.10.1     # the drone; datagrams from elsewhere are dropped and counted
  command_port: 8889        # the drone's command port
  local_command_port: 0     # our command port; 0 lets the system choose
  state_port: 8890          # ours: the drone sends state here
  video_port: 11111         # ours: the drone sends video here
  velocity_unit: dm/s       # unit of vgx, vgy, vgz (undocumented; dm/s measured): dm/s or cm/s
  reply_timeout_s: 7.0      # a command not answered by then is sent again
  retries: 3                # sends after the first before a command times out
  keepalive_s: 5.0          # a command at least this often (the drone lands after 15 s without)
  lost_after_s: 2.0         # silence that marks the link lost; it reconnects when the drone returns

bebop:  # Parrot Bebop 2, ARSDK3 (ARNetworkAL over UDP, ARStream2 RTP video)
  address: 192.168.42.1     # the drone; datagrams from elsewhere are dropped and counted
  discovery_port: 44444     # the drone's TCP handshake port
  d2c_port: 43210           # ours: the drone sends ARNetwork frames here
  stream_port: 55004        # ours: RTP video
  control_port: 55005       # ours: RTCP
  ack_timeout_s: 0.15       # an acknowledged command not acknowledged by then is sent again
  ack_retries: 5            # sends after the first before a command times out
  pcmd_period_s: 0.05       # stick commands while flight control is on (the drone wants 25-50 ms)
  lost_after_s: 5.0         # silence that marks the link lost; it reconnects when the drone returns

survey:  # the live survey (amaius survey, amaiusd)
  map_period_s: 5.0         # the live map is rebuilt with the SLAM's latest poses this often
  drone: tello              # amaiusd's drone: tello or bebop
  out_dir: ""               # amaiusd's surveys, one folder each; empty: $STATE_DIRECTORY, else ./surveys
  journal: true             # the crash-safe journal, journal.amj in the survey's folder (amaius finalize)
  journal_flush_s: 1.0      # written to the disk at least this often (at most 1 s)
  journal_state_s: 1.0      # the SLAM's poses and points journaled this often
  journal_sync: true        # fdatasync each flush: survives a power cut, not only a crash

server:  # the map-update server: TCP, JSON Lines (docs/protocol.md)
  enabled: true
  listen: 127.0.0.1         # an address other than loopback needs a token
  port: 7420
  token: ""                 # clients send {"type": "auth", "token": ...} first when set
  max_clients: 64
  client_queue_kb: 4096     # a client this far behind is dropped, with the reason logged
  max_bad_lines: 10         # malformed requests before a client is disconnected
  pose_rate_hz: 5           # pose lines per second
  telemetry_to: []          # UDP telemetry datagrams to these HOST:PORT addresses ...
  telemetry_rate_hz: 5      # ... this often

sim:  # amaius sim render: how the simulated drone measures, films and detects
  velocity_noise_m_s: 0.03      # telemetry velocity noise (standard deviation)
  velocity_bias_m_s: 0.01       # standard deviation of a constant horizontal velocity bias
  attitude_noise_rad: 0.005     # roll, pitch and yaw noise
  height_noise_m: 0.01          # height and time-of-flight noise
  stamp_jitter_s: 0.004         # mean extra delay of a telemetry datagram
  image_noise_sigma: 2.0        # sensor noise in grey levels
  vignetting: 0.25              # brightness lost in the image corners (0..1)
  exposure_swing: 0.08          # slow exposure drift, +- relative gain
  motion_blur: 1.0              # scale of the blur from camera motion; 0 disables it
  oracle_miss_probability: 0.3  # oracle detector (oracle_detections.csv): chance to miss a visible object
  oracle_false_positives_per_frame: 0.05  # mean random boxes per frame
  oracle_confusion_probability: 0.05      # chance to report another obstacle class
  oracle_box_jitter: 0.05                 # box noise relative to its size
  oracle_min_visible_fraction: 0.3        # less visible objects are not reported
  oracle_max_distance_m: 8.0              # farther objects are not reported

slam:  # monocular SLAM, made metric and gravity-aligned with the drone's telemetry
  features: 1500              # ORB features per frame
  pyramid_levels: 8           # image pyramid for ORB
  pyramid_scale: 1.2
  fast_threshold: 20          # FAST corner threshold per 30 px cell ...
  fast_min_threshold: 7       # ... retried at this where a cell has none
  init_min_matches: 100       # two-view initialisation: matches to try ...
  init_min_points: 50         # ... points it must triangulate ...
  init_min_parallax_deg: 1.0  # ... with at least this parallax
  min_tracked_points: 30      # fewer inliers and tracking is lost
  keyframe_min_interval_s: 0.1   # no two keyframes closer in time
  keyframe_max_interval_s: 1.0   # a keyframe at least this often while tracking
  keyframe_tracked_ratio: 0.9    # or when the frame tracks less than this share of the reference keyframe's points
  local_ba_iterations: 10     # local bundle adjustment per keyframe
  local_ba_max_s: 0.3         # its solver time limit
  new_map_after_lost_s: 3.0   # relocalisation failing this long starts a new map (the old one is kept)
  join_maps_within_s: 2.0     # once the flight is mapped, a metric map begun within this of the last one's last keyframe is joined to it (0: never)
  wait_for_mapping: false     # true: tracking waits for each keyframe's local mapping (offline, repeatable)
  scale: window               # window (sliding-window alignment with telemetry), initialisation (once, the paper's way) or none
  scale_window_keyframes: 300 # keyframes in the sliding window (a 60 s flight fits whole)
  scale_min_path_m: 0.3       # travel by telemetry before the first scale estimate
  telemetry_prior_sigma_m: 0.005 # once metric, each frame's centre is held to last frame's + the telemetry's displacement, at this sigma + 5 cm/s x the frame gap (0: off)
  telemetry_height_sigma_m: 0.02 # and its z, and the keyframes' in local BA, to the measured height at this sigma (0: off)
  telemetry_heading_sigma_deg: 0 # keyframes in local and final BA turned as the attitude turned, at this sigma (0: off; experimental, 0.5 tried)
  telemetry_bias_sigma_m_s: 0.01 # the velocity sensor's bias (it turns with the drone), estimated with this prior (0: none)
  video_delay_s: 0            # how much later than the telemetry of its moment a frame arrives (video encoding and its path), to begin with
  video_delay_search_s: 0     # each window alignment looks this far about the current delay for one the motion fits better (0: fixed; 0.3 for a drone whose delay is not known)
  loop_closure: true          # once the flight is mapped: loops closed (pose graph, fusion, global BA with the telemetry)
  final_adjustment_iterations: 20 # and a metric map with no loop adjusted whole with the telemetry's displacements and heights (0: off)
  scale_drift_correction: true # before both, a metric map whose scale crept (a Sim(3) pose graph fitted to the telemetry) corrected
  telemetry_in_bundle_adjustment: false # experimental: once metric, local BA also fits keyframe displacements to the telemetry's (broke the narrow passage's scale)

mapping:
  refine: amaius              # amaius (incremental, robust merging) or paper (Algorithm 1 of the seed paper)
  front_depth: percentile     # front face of a volume: percentile of the box's point depths, or closest (the paper)
  front_depth_percentile: 0.1
  rear_depth: bounded         # paper (front + mean of metric width and height), spread (the points' depths), or bounded (paper, cut at the points seen behind)
  box_margin: 0.1             # share of a box ignored at each edge when picking its map points
  min_points_in_box: 3        # fewer map points on the object (off the floor, within its depth): no volume (counted)
  max_floor_share: 0.5        # nor when more of them lie on the floor (a pattern on it; counted; 1: off)
  min_volume_m3: 0.005        # plausible volume for classes not in size_limits (the paper's ValidObject)
  max_volume_m3: 8.0
  size_limits:
    - {class: chair, min_volume_m3: 0.02, max_volume_m3: 1.5, max_length_m: 1.0}  # longer: not a chair, whatever the votes
    - {class: couch, min_volume_m3: 0.2, max_volume_m3: 6.0, max_length_m: 3.5, depth_m: 0.8}  # seen from the front alone: this deep
    - {class: bench, min_volume_m3: 0.05, max_volume_m3: 4.0, max_length_m: 3.0}
    - {class: dining table, min_volume_m3: 0.1, max_volume_m3: 5.0, max_length_m: 2.5, min_width_m: 0.4}  # two ends together no longer: one table; narrower: a piece of something
    - {class: bed, min_volume_m3: 0.5, max_volume_m3: 8.0, max_length_m: 2.5, min_width_m: 0.85}  # narrower: not a bed
    - {class: potted plant, min_volume_m3: 0.005, max_volume_m3: 2.0}
    - {class: tv, min_volume_m3: 0.005, max_volume_m3: 1.0}
    - {class: refrigerator, min_volume_m3: 0.2, max_volume_m3: 4.0}
    - {class: vase, min_volume_m3: 0.001, max_volume_m3: 0.3, max_length_m: 0.6}
    - {class: umbrella, min_volume_m3: 0.005, max_volume_m3: 1.5, max_length_m: 1.3}
    - {class: backpack, min_volume_m3: 0.005, max_volume_m3: 0.3, max_length_m: 0.8}
    - {class: suitcase, min_volume_m3: 0.01, max_volume_m3: 0.5, max_length_m: 1.0}
  paper_contain_margin_m: 0.15  # paper mode: VolumeContains tolerance
  paper_max_volume_ratio: 8.0   # paper mode: bigger over smaller volume that may still merge
  paper_min_appearances: 5      # paper mode: app_min
  merge_min_iou: 0.15           # amaius mode: 3D overlap that merges a volume into an object
  merge_min_shared_points: 0.3  # amaius mode: or this share of its map points already in the object
  min_observations: 5           # amaius mode: objects seen fewer times are not reported
  min_confidence: 0.3           # amaius mode: nor objects below this confidence
  keep_confidence: 0.2          # amaius mode: an object already reported (live) stays down to this
  floor_standing_classes: [bench, chair, couch, bed, dining table, toilet, refrigerator]
  max_floor_gap_m: 0.3          # amaius mode: nor those of the classes above whose underside is higher above the floor
  closed_base_classes: [couch, bed, refrigerator]  # amaius mode: nor those of these with the floor seen under them
  cell_m: 0.05                  # occupancy grid cell
  floor_clearance_m: 0.05       # map points this far above the floor are obstacles
  headroom_m: 2.03              # up to this height (ADA 307.4)
  min_points_per_cell: 4        # map points that make a cell occupied
  passage_max_width_m: 1.8      # free space narrower than this is a passage
  passage_min_length_m: 0.3
  turning_diameter_m: 1.525     # ADA 304.3 turning space
  protrusion_min_height_m: 0.685  # ADA 307.2: objects with their underside above this...
  protrusion_limit_m: 0.1         # ...may stick out this far into a path
  profiles:                     # verdicts per passage: pass >= pass_width_m; pinch down to pinch_width_m over at most pinch_max_length_m
    - {name: ada, pass_width_m: 0.915, pinch_width_m: 0.815, pinch_max_length_m: 0.61}
    - {name: manual wheelchair, pass_width_m: 0.915, pinch_width_m: 0.815, pinch_max_length_m: 0.61}
    - {name: powered wheelchair, pass_width_m: 1.0, pinch_width_m: 0.9, pinch_max_length_m: 0.61}
    - {name: scooter, pass_width_m: 1.1, pinch_width_m: 0.95, pinch_max_length_m: 0.61}
    - {name: walker, pass_width_m: 0.8, pinch_width_m: 0.7, pinch_max_length_m: 0.61}
  georeference: false           # true: map.geojson in WGS84 from the origin and rotation below
  origin_latitude_deg: 0.0
  origin_longitude_deg: 0.0
  rotation_deg: 0.0             # the map's x axis, clockwise from east
